// Bounded-memory training: descriptors spilled to disk and read back in
// small batches give exactly the models and experiment results of the
// in-memory path; the memory plan refuses a limit that cannot fit.
#include <gtest/gtest.h>

#include "classifiers/pipeline/bow_features.hpp"
#include "classifiers/pipeline/experiment.hpp"
#include "classifiers/pipeline/memory_plan.hpp"
#include "classifiers/pipeline/train_model.hpp"
#include "core/dataset.hpp"
#include "core/errors.hpp"
#include "core/image.hpp"
#include "support/test_support.hpp"

namespace centrist::pipeline {
namespace {

struct Loaded {
  core::Dataset data;
  LoadedImages in_memory, streamed;
};

const Loaded& loaded() {
  static const Loaded l = [] {
    static testing::ScratchDir dir("pipeline-streaming");
    testing::write_synthetic_dataset(dir / "data", 3, 8, 72, 88);
    Loaded out;
    out.data = core::scan_dataset(dir / "data");
    LoadOptions memory;
    memory.descriptor_memory_bytes = codebook::DescriptorStore::kUnlimited;
    out.in_memory = load_images(out.data, memory, core::DenseParams{});
    LoadOptions streamed;
    streamed.descriptor_memory_bytes = 0;  // every image on disk
    streamed.batch_bytes = 1;              // one image per batch
    out.streamed = load_images(out.data, streamed, core::DenseParams{});
    return out;
  }();
  return l;
}

TEST(Streaming, DescriptorsGoToDiskAndBackUnchanged) {
  const Loaded& l = loaded();
  ASSERT_FALSE(l.in_memory.descriptors.on_disk());
  ASSERT_TRUE(l.streamed.descriptors.on_disk());
  ASSERT_TRUE(l.streamed.mirrored_descriptors.on_disk());
  std::vector<std::size_t> all(l.data.images.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  EXPECT_TRUE(l.streamed.descriptors.load(all) == l.in_memory.descriptors.load(all));
  EXPECT_TRUE(l.streamed.mirrored_descriptors.load(all) == l.in_memory.mirrored_descriptors.load(all));
}

TEST(Streaming, TrainsTheSameModelAsInMemory) {
  const Loaded& l = loaded();
  TrainParams params;
  params.codebook.kmeans.k = 12;
  const std::vector<std::size_t> train = {0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22};
  const Model a = train_model(l.in_memory, train, params, {});
  const Model b = train_model(l.streamed, train, params, {});
  EXPECT_EQ(a.bow()->codebook().quantised_centres(), b.bow()->codebook().quantised_centres());
  for (std::size_t i = 1; i < l.data.images.size(); i += 2) {
    const cv::Mat image = core::load_gray(l.data.images[i].path);
    const Prediction pa = a.predict(image), pb = b.predict(image);
    EXPECT_EQ(pa.label, pb.label);
    EXPECT_EQ(pa.scores, pb.scores);
  }
}

TEST(Streaming, ExperimentResultsAreTheSame) {
  const Loaded& l = loaded();
  std::vector<ExperimentConfig> configs = standard_configs("bow-hik");
  configs.front().params.codebook.kmeans.k = 10;
  ExperimentParams ep;
  ep.splits = 2;
  ep.train_per_class = 4;
  const ExperimentResult a = run_experiment(l.in_memory, configs, ep);
  const ExperimentResult b = run_experiment(l.streamed, configs, ep);
  ASSERT_EQ(a.configs.size(), 1u);
  for (std::size_t s = 0; s < 2; ++s) {
    EXPECT_EQ(a.configs[0].splits[s].mean_per_class_accuracy, b.configs[0].splits[s].mean_per_class_accuracy);
    EXPECT_TRUE(a.configs[0].splits[s].confusion.per_class_accuracy() == b.configs[0].splits[s].confusion.per_class_accuracy());
  }
}

TEST(Streaming, CodebookImagesAreASeededSubsetInListOrder) {
  const std::vector<std::size_t> images = {9, 3, 7, 1, 5, 0, 8};
  EXPECT_EQ(codebook_images(images, 0, 1), images);
  EXPECT_EQ(codebook_images(images, 7, 1), images);
  const std::vector<std::size_t> some = codebook_images(images, 4, 1);
  ASSERT_EQ(some.size(), 4u);
  EXPECT_EQ(some, codebook_images(images, 4, 1));
  std::size_t at = 0;  // a subsequence of `images`
  for (std::size_t v : some) {
    while (at < images.size() && images[at] != v) ++at;
    EXPECT_LT(at, images.size()) << v;
  }
}

TEST(MemoryPlan, GramMatrixBeyondTheLimitIsRefusedWithAdvice) {
  TrainParams params;  // bag of words, HIK SVM, mirror images
  LoadOptions load = load_options_for(params);
  fit_load_options(load, std::uint64_t{8} << 30);
  const MemoryPlan plan = training_memory_plan(params, load, 60000, 60000, 256);
  // 120,000 samples with the mirror images: a 57.6 GB Gram matrix.
  EXPECT_GT(plan.total(), std::uint64_t{50} << 30);
  try {
    plan.require_within(std::uint64_t{8} << 30, "train", "use --classifier hik-linear");
    FAIL() << "no error";
  } catch (const ResourceError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("Gram matrix of 120000 training samples"), std::string::npos) << m;
    EXPECT_NE(m.find("8.00 GiB"), std::string::npos) << m;
    EXPECT_NE(m.find("--classifier hik-linear"), std::string::npos) << m;
    EXPECT_NE(m.find("--memory-limit"), std::string::npos) << m;
    EXPECT_EQ(e.bytes_available(), std::uint64_t{8} << 30);
  }
  params.classifier = classifiers::default_params(classifiers::ClassifierKind::hik_linear);
  const MemoryPlan linear = training_memory_plan(params, load, 60000, 60000, 256);
  EXPECT_LT(linear.total(), std::uint64_t{6} << 30) << linear.describe();
  EXPECT_NO_THROW(linear.require_within(std::uint64_t{6} << 30, "train", ""));
}

TEST(MemoryPlan, LoadOptionsFollowTheLimit) {
  LoadOptions load;
  fit_load_options(load, std::uint64_t{64} << 30);
  EXPECT_EQ(load.descriptor_memory_bytes, LoadOptions::kDefaultDescriptorMemory);
  EXPECT_EQ(load.batch_bytes, LoadOptions::kDefaultBatchBytes);
  fit_load_options(load, std::uint64_t{512} << 20);
  EXPECT_EQ(load.descriptor_memory_bytes, std::uint64_t{64} << 20);
  EXPECT_EQ(load.batch_bytes, std::uint64_t{32} << 20);
}

}  // namespace
}  // namespace centrist::pipeline
