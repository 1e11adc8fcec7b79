#include "codebook/cache_sample_patches.hpp"

#include <gtest/gtest.h>

#include "codebook/descriptor_cache.hpp"
#include "codebook/train_codebook.hpp"
#include "core/dataset.hpp"
#include "core/errors.hpp"
#include "core/image.hpp"
#include "support/test_support.hpp"

namespace centrist::codebook {
namespace {
namespace fs = std::filesystem;

bool same_patches(const PatchSet& a, const PatchSet& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.nnz(i) != b.nnz(i) || !std::equal(a.bins(i), a.bins(i) + a.nnz(i), b.bins(i)) ||
        !std::equal(a.values(i), a.values(i) + a.nnz(i), b.values(i))) {
      return false;
    }
  }
  return true;
}

TEST(CacheSamplePatches, SameSampleAndCodebookAsFromTheFiles) {
  centrist::testing::ScratchDir dir("cache-sample");
  centrist::testing::write_synthetic_dataset(dir / "data", 3, 5, 80, 100);
  const core::Dataset data = core::scan_dataset(dir / "data");
  std::vector<fs::path> files;
  for (const auto& im : data.images) files.push_back(im.path);
  DescriptorCache cache;
  const DescribedSet all = cache.describe(files, {}, core::DenseParams{});
  ASSERT_EQ(all.descriptors.image_count(), files.size());

  // A "training split": some images, not in file order.
  const std::vector<std::size_t> train = {7, 0, 3, 12, 9, 4};
  std::vector<fs::path> train_files;
  for (const std::size_t i : train) train_files.push_back(files[i]);
  CodebookTrainingParams params;
  params.sample.seed = 11;
  params.kmeans.k = 8;
  params.kmeans.max_iterations = 5;
  EXPECT_TRUE(same_patches(sample_packed_patches(all.descriptors, train, params.sample),
                           sample_patches(train_files, params.sample)));
  params.sample.fraction = 0.6;
  params.sample.patch.normalization = PatchNormalization::sqrt;
  EXPECT_TRUE(same_patches(sample_packed_patches(all.descriptors, train, params.sample),
                           sample_patches(train_files, params.sample)));
  const KMeansResult packed = train_codebook_packed(all.descriptors, train, params);
  const KMeansResult from_files = train_codebook(train_files, params, core::ResolutionChoice::parse("native"));
  EXPECT_EQ(packed.labels, from_files.labels);
  EXPECT_EQ(packed.codebook.quantised_centres(), from_files.codebook.quantised_centres());
  EXPECT_EQ(packed.codebook.dense_params(), params.sample.dense);
}

TEST(TrainCodebookImages, SameSampleAndCodebookAsFromTheFiles) {
  centrist::testing::ScratchDir dir("codebook-images");
  centrist::testing::write_synthetic_dataset(dir / "data", 3, 4, 70, 90);
  std::vector<fs::path> files;
  std::vector<cv::Mat> images;
  for (const auto& im : core::scan_dataset(dir / "data").images) {
    files.push_back(im.path);
    images.push_back(core::load_gray(im.path));
  }
  cv::Mat1b wider(images[1].rows, images[1].cols + 9, std::uint8_t{0});
  images[1].copyTo(wider(cv::Rect(0, 0, images[1].cols, images[1].rows)));
  images[1] = wider(cv::Rect(0, 0, images[1].cols, images[1].rows));  // the same pixels, rows not contiguous
  CodebookTrainingParams params;
  params.sample.seed = 5;
  params.sample.fraction = 0.5;
  params.kmeans.k = 6;
  params.kmeans.kernel = CodebookKernel::hik;
  const core::WorkingResolution half{40};
  EXPECT_TRUE(same_patches(sample_patches(images, params.sample, half), sample_patches(files, params.sample, half)));
  for (const core::ResolutionChoice choice : {core::ResolutionChoice{}, core::ResolutionChoice::parse("native")}) {
    const KMeansResult from_images = train_codebook(images, params, choice);
    const KMeansResult from_files = train_codebook(files, params, choice);
    EXPECT_EQ(from_images.labels, from_files.labels);
    EXPECT_EQ(from_images.codebook.centres(), from_files.codebook.centres());
    EXPECT_EQ(from_images.codebook.resolution(), from_files.codebook.resolution());
    EXPECT_EQ(from_images.codebook.dense_params(), params.sample.dense);
  }

  images[2] = cv::Mat1b(17, 40, std::uint8_t{9});
  try {
    sample_patches(images, params.sample);
    ADD_FAILURE() << "a 40x17 image was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "image 2") << e.what();
  }
  params.kmeans.k = 100000;
  images[2] = images[1];
  EXPECT_THROW(train_codebook(images, params), std::invalid_argument);
}

TEST(CacheSamplePatches, RejectsOtherGridsAndBadIndices) {
  centrist::testing::ScratchDir dir("cache-sample-bad");
  centrist::testing::write_synthetic_dataset(dir / "data", 2, 2, 70, 70);
  std::vector<fs::path> files;
  for (const auto& im : core::scan_dataset(dir / "data").images) files.push_back(im.path);
  DescriptorCache cache;
  const DescribedSet fine = cache.describe(files, {}, core::DenseParams{16, 4});
  PatchSampleParams params;  // 16 every 8
  EXPECT_THROW(sample_packed_patches(fine.descriptors, {0, 1}, params), std::invalid_argument);
  params.dense.step = 4;
  EXPECT_NO_THROW(sample_packed_patches(fine.descriptors, {0, 1}, params));
  EXPECT_THROW(sample_packed_patches(fine.descriptors, {0, 4}, params), std::invalid_argument);
  CodebookTrainingParams many;
  many.sample = params;
  many.kmeans.k = 100000;
  EXPECT_THROW(train_codebook_packed(fine.descriptors, {0}, many), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::codebook
