// The training pipeline: loading with unreadable images, determinism over
// seeds and TBB threads, and accuracy on held-out synthetic images.
#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <tbb/global_control.h>

#include "classifiers/metrics.hpp"
#include "classifiers/nearest_neighbor.hpp"
#include "classifiers/pipeline/bow_features.hpp"
#include "classifiers/pipeline/feature_rows.hpp"
#include "classifiers/pipeline/pact_features.hpp"
#include "classifiers/pipeline/train_model.hpp"
#include "core/dataset.hpp"
#include "core/errors.hpp"
#include "core/image.hpp"
#include "core/model_file.hpp"
#include "support/test_support.hpp"

namespace centrist::pipeline {
namespace {
namespace fs = std::filesystem;

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
}

std::vector<std::size_t> all_images(const core::Dataset& data) {
  std::vector<std::size_t> all(data.images.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return all;
}

LoadOptions both() {
  LoadOptions o;
  o.descriptors = true;
  o.gray = true;
  o.image.min_side = core::pact_min_image_side(2);
  return o;
}

// The saved bytes of a model without the fields that record when and how
// fast it was trained.
std::string timeless_bytes(const Model& m, const fs::path& file) {
  ModelProvenance p = m.provenance();
  p.created.clear();
  p.stage_seconds.clear();
  const Model copy = m.bow() ? Model::bag_of_words(*m.bow(), m.classifier(), m.class_names(), p)
                             : Model::spatial_pact(*m.pact(), m.classifier(), m.class_names(), p);
  copy.save(file);
  return core::read_whole_file(file);
}

TEST(LoadImages, UnreadableImagesAreRecordedNotThrown) {
  testing::ScratchDir dir("pipeline-unreadable");
  testing::write_synthetic_dataset(dir / "data", 3, 5);
  write_text(dir / "data" / "class1" / "empty.jpg", "");
  write_text(dir / "data" / "class1" / "notes.png", "this is not an image\n");
  const core::Dataset data = core::scan_dataset(dir / "data");
  ASSERT_EQ(data.images.size(), 17u);
  const LoadedImages loaded = load_images(data, both(), core::DenseParams{});
  ASSERT_EQ(loaded.usable.size(), 17u);
  ASSERT_EQ(loaded.failures.size(), 2u);
  EXPECT_EQ(loaded.usable_count(), 15u);
  std::vector<std::string> bad_names;
  for (std::size_t i = 0; i < data.images.size(); ++i) {
    const std::string name = data.images[i].path.filename().string();
    const bool bad = name == "empty.jpg" || name == "notes.png";
    EXPECT_EQ(loaded.usable[i], !bad) << name;
    EXPECT_EQ(loaded.gray[i].empty(), bad) << name;
    if (bad) bad_names.push_back(name);
  }
  EXPECT_EQ(bad_names.size(), 2u);
  // Each failure names its file.
  for (const char* name : {"empty.jpg", "notes.png"}) {
    EXPECT_EQ(std::count_if(loaded.failures.begin(), loaded.failures.end(),
                            [&](const std::string& f) { return f.find(name) != std::string::npos; }),
              1)
        << name;
  }
  // The descriptors hold exactly the usable images, in dataset order.
  EXPECT_EQ(loaded.descriptors.image_count(), 15u);
  std::size_t expected_row = 0;
  for (std::size_t i = 0; i < data.images.size(); ++i) {
    if (!loaded.usable[i]) continue;
    EXPECT_EQ(loaded.packed_index[i], expected_row++);
  }
  EXPECT_EQ(loaded.usable_only(all_images(data)).size(), 15u);

  // Training on every image skips the two and says so.
  TrainParams params;
  params.codebook.kmeans.k = 16;
  const Model m = train_model(loaded, all_images(data), params, {});
  EXPECT_EQ(m.provenance().training_images, 15u);
  EXPECT_EQ(m.provenance().skipped_images, 2u);
}

TEST(LoadImages, ClassWithoutReadableImageNamesTheFolder) {
  testing::ScratchDir dir("pipeline-deadclass");
  testing::write_synthetic_dataset(dir / "data", 2, 3);
  fs::create_directories(dir / "data" / "broken_class");
  write_text(dir / "data" / "broken_class" / "only.jpg", "");
  const core::Dataset data = core::scan_dataset(dir / "data");
  try {
    (void)load_images(data, both(), core::DenseParams{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("broken_class"), std::string::npos) << e.what();
  }
}

TEST(LoadImages, TooSmallImagesAreUnusable) {
  testing::ScratchDir dir("pipeline-small");
  testing::write_synthetic_dataset(dir / "data", 2, 3);
  // 17 px: one pixel short of a 16x16 patch plus the census border; 18 px: enough.
  testing::write_synthetic_dataset(dir / "tiny", 1, 1, 17, 40);
  testing::write_synthetic_dataset(dir / "small", 1, 1, 18, 18);
  fs::copy_file(dir / "tiny" / "class0" / "img_0000.png", dir / "data" / "class0" / "tiny.png");
  fs::copy_file(dir / "small" / "class0" / "img_0000.png", dir / "data" / "class1" / "small.png");
  const core::Dataset data = core::scan_dataset(dir / "data");
  const LoadedImages loaded = load_images(data, both(), core::DenseParams{});
  EXPECT_EQ(loaded.usable_count(), 7u);
  ASSERT_EQ(loaded.failures.size(), 1u);
  EXPECT_NE(loaded.failures[0].find("tiny.png"), std::string::npos) << loaded.failures[0];
  // A larger minimum leaves out the 18 px image too.
  LoadOptions o = both();
  o.image.min_side = 19;
  EXPECT_EQ(load_images(data, o, core::DenseParams{}).usable_count(), 6u);
}

class TrainModel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("pipeline-train");
    testing::write_synthetic_dataset(*dir_ / "data", 5, 16, 96, 112, 21);
    data_ = new core::Dataset(core::scan_dataset(*dir_ / "data"));
    loaded_ = new LoadedImages(load_images(*data_, both(), core::DenseParams{}));
  }
  static void TearDownTestSuite() {
    delete loaded_;
    delete data_;
    delete dir_;
  }
  static TrainParams bow_params(std::uint64_t seed) {
    TrainParams p;
    p.codebook.kmeans.k = 16;
    p.seed = seed;
    return p;
  }
  static TrainParams pact_params(std::uint64_t seed) {
    TrainParams p;
    p.encoder = EncoderKind::pact;
    p.seed = seed;
    return p;
  }
  static fs::path file(const std::string& name) { return *dir_ / name; }

  static testing::ScratchDir* dir_;
  static core::Dataset* data_;
  static LoadedImages* loaded_;
};
testing::ScratchDir* TrainModel::dir_ = nullptr;
core::Dataset* TrainModel::data_ = nullptr;
LoadedImages* TrainModel::loaded_ = nullptr;

TEST_F(TrainModel, SameSeedSameModel) {
  const auto train = core::random_split(*data_, 8, 1).train;
  for (const TrainParams& params : {bow_params(4), pact_params(4)}) {
    const std::string a = timeless_bytes(train_model(*loaded_, train, params, {}), file("a.cnt"));
    const std::string b = timeless_bytes(train_model(*loaded_, train, params, {}), file("b.cnt"));
    EXPECT_EQ(a, b) << to_string(params.encoder);
  }
  // Another seed gives another codebook.
  const Model m4 = train_model(*loaded_, train, bow_params(4), {});
  const Model m5 = train_model(*loaded_, train, bow_params(5), {});
  EXPECT_NE(core::serialize_to_string(m4.bow()->codebook()), core::serialize_to_string(m5.bow()->codebook()));
}

TEST_F(TrainModel, SameModelWithOneOrTwoThreads) {
  const auto train = core::random_split(*data_, 8, 2).train;
  for (const TrainParams& params : {bow_params(6), pact_params(6)}) {
    std::string bytes[2];
    for (int threads = 1; threads <= 2; ++threads) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
      // Loading (descriptors, gray images) runs under the limit too.
      const LoadedImages loaded = load_images(*data_, both(), core::DenseParams{});
      bytes[threads - 1] = timeless_bytes(train_model(loaded, train, params, {}), file("t.cnt"));
    }
    EXPECT_EQ(bytes[0], bytes[1]) << to_string(params.encoder);
  }
}

TEST_F(TrainModel, HeldOutImagesAreClassifiedWellAboveChance) {
  const core::Split split = core::random_split(*data_, 8, 9);
  for (const TrainParams& params : {bow_params(9), pact_params(9)}) {
    ModelProvenance provenance;
    provenance.train_per_class = 8;
    const Model m = train_model(*loaded_, split.train, params, provenance);
    EXPECT_EQ(m.provenance().training_images, 40u);
    EXPECT_EQ(m.provenance().train_per_class, 8u);
    EXPECT_GE(m.provenance().training_accuracy, 0.9);
    std::vector<int> truth, predicted;
    for (std::size_t i : split.test) {
      truth.push_back(data_->images[i].label);
      predicted.push_back(m.predict(core::load_gray(data_->images[i].path)).label);
    }
    const classifiers::ConfusionMatrix cm(truth, predicted, 5);
    EXPECT_GT(cm.mean_per_class_accuracy(), 0.7) << to_string(params.encoder);
    // The pipeline's own feature functions agree with Model::features.
    if (m.bow()) {
      const RowMatrixXf X = bow_features(*m.bow(), *loaded_);
      const std::size_t i = split.test.front();
      const std::vector<float> f = m.features(core::load_gray(data_->images[i].path));
      ASSERT_EQ(static_cast<std::size_t>(X.cols()), f.size());
      for (std::size_t d = 0; d < f.size(); ++d) EXPECT_EQ(X(static_cast<Eigen::Index>(loaded_->packed_index[i]), static_cast<Eigen::Index>(d)), f[d]);
    } else {
      const RowMatrixXf X = pact_features(*m.pact(), *loaded_, {split.test.front()});
      const std::vector<float> f = m.features(core::load_gray(data_->images[split.test.front()].path));
      ASSERT_EQ(static_cast<std::size_t>(X.cols()), f.size());
      for (std::size_t d = 0; d < f.size(); ++d) EXPECT_EQ(X(0, static_cast<Eigen::Index>(d)), f[d]);
    }
  }
}

// With mirror_training the classifier's training set is the training images
// followed by their mirror images. A 1-NN classifier keeps its training set,
// so it can be compared with the features the model gives flipped images.
TEST_F(TrainModel, MirrorImagesJoinTheTrainingSet) {
  const auto train = core::random_split(*data_, 4, 3).train;
  const auto n = static_cast<Eigen::Index>(train.size());
  for (TrainParams params : {bow_params(3), pact_params(3)}) {
    params.classifier = classifiers::NearestNeighborParams{};
    for (bool mirror : {false, true}) {
      params.mirror_training = mirror;
      const Model m = train_model(*loaded_, train, params, {});
      const auto* nn = dynamic_cast<const classifiers::NearestNeighbor*>(&m.classifier().get());
      ASSERT_NE(nn, nullptr);
      ASSERT_EQ(nn->samples().rows(), mirror ? 2 * n : n) << to_string(params.encoder);
      EXPECT_EQ(m.provenance().training_images, train.size());
      Eigen::Index differing = 0;
      for (Eigen::Index k = 0; k < n; ++k) {
        const cv::Mat1b gray = core::load_gray(data_->images[train[static_cast<std::size_t>(k)]].path);
        cv::Mat1b flipped;
        cv::flip(gray, flipped, 1);
        const std::vector<float> original = m.features(gray);
        ASSERT_EQ(Eigen::VectorXf(nn->samples().row(k).transpose()),
                  Eigen::Map<const Eigen::VectorXf>(original.data(), static_cast<Eigen::Index>(original.size())));
        if (!mirror) continue;
        const std::vector<float> mirrored = m.features(flipped);
        ASSERT_EQ(Eigen::VectorXf(nn->samples().row(n + k).transpose()),
                  Eigen::Map<const Eigen::VectorXf>(mirrored.data(), static_cast<Eigen::Index>(mirrored.size())))
            << to_string(params.encoder) << ", mirror image of training image " << k;
        if (mirrored != original) ++differing;
      }
      // Synthetic stripes and blobs can be left-right symmetric; most images are not.
      if (mirror) {
        EXPECT_GT(differing, n / 2) << to_string(params.encoder);
      }
    }
  }
}

// Multi-scale training: after the originals and their mirror images, the
// shrunk copies and theirs, each row the features of that copy.
TEST_F(TrainModel, ShrunkCopiesJoinTheTrainingSet) {
  LoadOptions o = both();
  o.copy_scales = {0.5, 0.75};
  const LoadedImages loaded = load_images(*data_, o, core::DenseParams{});
  ASSERT_EQ(loaded.copy_descriptors.size(), 2u);
  EXPECT_EQ(loaded.copy_descriptors[1].image_count(), loaded.descriptors.image_count());
  EXPECT_EQ(loaded.mirrored_copy_descriptors[0].image_count(), loaded.descriptors.image_count());
  const auto train = core::random_split(*data_, 4, 3).train;
  const auto n = static_cast<Eigen::Index>(train.size());
  for (TrainParams params : {bow_params(3), pact_params(3)}) {
    params.classifier = classifiers::NearestNeighborParams{};
    params.augment_scales = o.copy_scales;
    const Model m = train_model(loaded, train, params, {});
    EXPECT_EQ(m.provenance().augment_scales, o.copy_scales);
    const auto* nn = dynamic_cast<const classifiers::NearestNeighbor*>(&m.classifier().get());
    ASSERT_NE(nn, nullptr);
    ASSERT_EQ(nn->samples().rows(), 6 * n) << to_string(params.encoder);
    for (Eigen::Index k = 0; k < n; ++k) {
      const cv::Mat1b gray = core::load_gray(data_->images[train[static_cast<std::size_t>(k)]].path);
      for (std::size_t c = 0; c < o.copy_scales.size(); ++c) {
        const cv::Mat1b copy = core::scaled_copy(gray, o.copy_scales[c], loaded.image.min_side);
        ASSERT_LT(copy.cols, gray.cols);
        const auto row = [&](Eigen::Index r) { return Eigen::VectorXf(nn->samples().row(r).transpose()); };
        const auto features = [&](const cv::Mat1b& image) {
          const std::vector<float> f = m.features(image);
          return Eigen::VectorXf(Eigen::Map<const Eigen::VectorXf>(f.data(), static_cast<Eigen::Index>(f.size())));
        };
        const auto first = static_cast<Eigen::Index>(2 * (c + 1)) * n;
        ASSERT_EQ(row(first + k), features(copy)) << to_string(params.encoder) << ", copy " << c << " of image " << k;
        ASSERT_EQ(row(first + n + k), features(core::mirror_image(copy)))
            << to_string(params.encoder) << ", mirror image of copy " << c << " of image " << k;
      }
    }
  }
  // Bag of words needs the copies' descriptors; the fixture's images have none.
  TrainParams p = bow_params(3);
  p.augment_scales = {0.5};
  EXPECT_THROW(train_model(*loaded_, train, p, {}), std::invalid_argument);
  EXPECT_EQ(load_options_for(p).copy_scales, p.augment_scales);
}

// `train --train-per-class`: only the training images get their mirror
// images and copies described, and the model is the one of a full load.
TEST_F(TrainModel, ViewsOfTheTrainingImagesOnlyGiveTheSameModel) {
  const auto train = core::random_split(*data_, 4, 3).train;
  LoadOptions full = both();
  full.copy_scales = {0.5, 0.75};
  LoadOptions some = full;
  some.view_images = train;
  const LoadedImages all_views = load_images(*data_, full, core::DenseParams{});
  const LoadedImages train_views = load_images(*data_, some, core::DenseParams{});
  EXPECT_EQ(train_views.descriptors.image_count(), all_views.descriptors.image_count());
  EXPECT_EQ(train_views.mirrored_descriptors.image_count(), train.size());
  EXPECT_EQ(train_views.copy_descriptors[1].image_count(), train.size());
  EXPECT_EQ(train_views.mirrored_copy_descriptors[0].image_count(), train.size());
  TrainParams params = bow_params(3);
  params.augment_scales = full.copy_scales;
  const Model a = train_model(all_views, train, params, {});
  const Model b = train_model(train_views, train, params, {});
  const fs::path dir = fs::temp_directory_path() / ("centrist_views_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  EXPECT_EQ(timeless_bytes(a, dir / "a.cnt"), timeless_bytes(b, dir / "b.cnt"));
  fs::remove_all(dir);
  // A held-out image has no mirror image to encode.
  std::vector<std::size_t> held_out;
  for (std::size_t i = 0; i < data_->images.size(); ++i)
    if (std::find(train.begin(), train.end(), i) == train.end()) held_out.push_back(i);
  ASSERT_FALSE(held_out.empty());
  EXPECT_NO_THROW(train_views.rows({0, false}, held_out));
  EXPECT_THROW(train_views.rows({0, true}, held_out), std::invalid_argument);
  EXPECT_THROW(train_views.rows({1, false}, held_out), std::invalid_argument);
  some.view_images = {data_->images.size()};
  EXPECT_THROW(load_images(*data_, some, core::DenseParams{}), std::invalid_argument);
}

TEST(TrainParams, AugmentScalesAreShrinkFactors) {
  TrainParams p;
  for (const std::vector<double>& bad : {std::vector<double>{1.0}, {0.05}, {0.0}, {-0.5}, {1.5}, {0.5, 0.5}}) {
    p.augment_scales = bad;
    EXPECT_THROW(p.validate(), std::invalid_argument) << bad.front();
  }
  p.augment_scales = {0.5, 0.75};
  EXPECT_NO_THROW(p.validate());
  EXPECT_EQ(p.samples_per_image(), 6u);
  p.mirror_training = false;
  EXPECT_EQ(p.samples_per_image(), 3u);
}

TEST_F(TrainModel, MirrorTrainingWithoutMirrorDescriptorsIsAnInvalidArgument) {
  LoadOptions o = both();
  o.mirrored = false;
  const LoadedImages loaded = load_images(*data_, o, core::DenseParams{});
  EXPECT_TRUE(loaded.mirrored_descriptors.empty());
  const auto train = core::random_split(*data_, 4, 3).train;
  EXPECT_THROW(train_model(loaded, train, bow_params(3), {}), std::invalid_argument);
  TrainParams p = bow_params(3);
  p.mirror_training = false;
  EXPECT_NO_THROW(train_model(loaded, train, p, {}));
  EXPECT_FALSE(load_options_for(p).mirrored);
  EXPECT_TRUE(load_options_for(bow_params(3)).mirrored);
  EXPECT_FALSE(load_options_for(pact_params(3)).descriptors);
}

// The experiment's block cache gives the features computed from the pixels.
TEST_F(TrainModel, PactBlockCacheGivesThePixelFeatures) {
  const auto train = core::random_split(*data_, 4, 3).train;
  const PactBlockCache cache = pact_block_cache(*loaded_, 2, true, true);
  {
    core::PactParams p;
    p.sobel = true;  // both channels
    const core::SpatialPact pact = train_pact_on(*loaded_, train, p);
    EXPECT_EQ(core::serialize_to_string(train_pact_on(cache, *loaded_, train, p)), core::serialize_to_string(pact));
    EXPECT_EQ(pact_features(pact, cache, train, false), pact_features(pact, *loaded_, train));
    EXPECT_EQ(pact_features(pact, cache, train, true), mirrored_pact_features(pact, *loaded_, train));
  }
  const PactBlockCache plain = pact_block_cache(*loaded_, 2, false, false);
  core::PactParams with_sobel;
  with_sobel.sobel = true;
  EXPECT_THROW(train_pact_on(plain, *loaded_, train, with_sobel), std::invalid_argument);
  const core::SpatialPact pact = train_pact_on(plain, *loaded_, train, core::PactParams{});
  EXPECT_THROW(pact_features(pact, plain, train, true), std::invalid_argument);
}

TEST_F(TrainModel, TooFewPatchesForTheCodebookIsAnInvalidArgument) {
  codebook::CodebookTrainingParams p;
  p.kmeans.k = 100000;
  EXPECT_THROW(train_codebook_on(*loaded_, {0, 1}, p), std::invalid_argument);
}

TEST(TrainParams, RbfGammaScalesWithTheFeatureLength) {
  TrainParams p;
  p.encoder = EncoderKind::pact;
  auto svm = std::get<classifiers::KernelSvmParams>(p.classifier_params(1302));
  EXPECT_DOUBLE_EQ(svm.kernel.gamma, 0x1p-7);
  svm = std::get<classifiers::KernelSvmParams>(p.classifier_params(651));
  EXPECT_DOUBLE_EQ(svm.kernel.gamma, 0x1p-6);
  p.rbf_gamma_per_dimension = false;
  svm = std::get<classifiers::KernelSvmParams>(p.classifier_params(651));
  EXPECT_DOUBLE_EQ(svm.kernel.gamma, 0x1p-7);
  EXPECT_EQ(classifiers::kind_of(TrainParams{}.classifier_params()), classifiers::ClassifierKind::hik_svm);
}

TEST(TrainParams, InvalidNestedParamsAreRejected) {
  TrainParams p;
  p.codebook.kmeans.k = 0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = TrainParams{};
  p.pact.components = 0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}
}  // namespace
}  // namespace centrist::pipeline
