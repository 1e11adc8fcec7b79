#include "codebook/bow_encoder.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <numeric>

#include "bow_test_util.hpp"
#include "core/spatial_pyramid.hpp"

namespace centrist::codebook {
namespace {

using testing::euclidean_codebook;
using testing::hik_codebook;
using testing::sample_descriptors;

TEST(BowEncoder, PyramidCountsArePatchesPerBlock) {
  const auto images = sample_descriptors(5, 120, 150, 1);
  const Codebook cb = euclidean_codebook(images, 12, PatchParams{}, 2);
  BowParams raw;
  raw.normalization = BowNormalization::none;
  raw.weighting = LevelWeighting::uniform;
  const BowEncoder encoder(cb, raw);
  ASSERT_EQ(encoder.dimension(), 12u * 31u);
  for (const auto& d : images) {
    std::vector<int> words;
    cb.assign(d, words);
    const std::vector<float> v = encoder.encode(d);
    const auto blocks = core::pyramid_blocks(2, d.image_width, d.image_height);
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      std::size_t inside = 0;
      for (std::size_t i = 0; i < d.count(); ++i) inside += (words[i] >= 0 && blocks[b].rect.contains(d.centres[i])) ? 1 : 0;
      const float sum = std::accumulate(v.begin() + static_cast<std::ptrdiff_t>(b * 12),
                                        v.begin() + static_cast<std::ptrdiff_t>((b + 1) * 12), 0.0f);
      ASSERT_EQ(sum, static_cast<float>(inside)) << "block " << b;
    }
    // Level 0 counts every patch the codebook keeps.
    const auto kept = static_cast<float>(std::count_if(words.begin(), words.end(), [](int w) { return w >= 0; }));
    EXPECT_EQ(std::accumulate(v.begin(), v.begin() + 12, 0.0f), kept);
  }
}

TEST(BowEncoder, EqualsAssignmentPlusPyramidForBothKernels) {
  const auto images = sample_descriptors(5, 90, 110, 3);
  PatchParams sqrt_params;
  sqrt_params.normalization = PatchNormalization::sqrt;
  const Codebook books[] = {euclidean_codebook(images, 9, PatchParams{}, 4), hik_codebook(images, 9, PatchParams{}, 5),
                            euclidean_codebook(images, 9, sqrt_params, 6)};
  for (const Codebook& cb : books) {
    for (const auto normalization : {BowNormalization::level, BowNormalization::block, BowNormalization::global}) {
      BowParams params;
      params.normalization = normalization;
      const BowEncoder encoder(cb, params);
      for (const auto& d : images) {
        std::vector<int> words;
        cb.assign(d, words);
        EXPECT_EQ(encoder.encode(d), bow_pyramid(words, d.centres, cb.size(), d.image_width, d.image_height, params));
      }
    }
  }
}

TEST(BowEncoder, EncodeAllMatchesOneByOneWhateverTheThreads) {
  const auto images = sample_descriptors(9, 100, 130, 7);
  const Codebook cb = hik_codebook(images, 16, PatchParams{}, 8);
  const BowEncoder encoder(cb);
  PackedDescriptors set;
  for (const auto& d : images) set.append(d);
  RowMatrixXf one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = encoder.encode_all(set);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = encoder.encode_all(set);
  }
  ASSERT_EQ(one.rows(), 9);
  ASSERT_EQ(one.cols(), static_cast<Eigen::Index>(encoder.dimension()));
  EXPECT_TRUE(one == two);
  for (std::size_t i = 0; i < images.size(); ++i) {
    const std::vector<float> v = encoder.encode(images[i]);
    ASSERT_TRUE(std::equal(v.begin(), v.end(), one.row(static_cast<Eigen::Index>(i)).data())) << i;
  }
}

TEST(BowEncoder, FlannAssignmentGivesValidVectors) {
  const auto images = sample_descriptors(4, 90, 90, 9);
  const Codebook cb = euclidean_codebook(images, 20, PatchParams{}, 10);
  AssignOptions flann;
  flann.method = AssignMethod::flann;
  const BowEncoder encoder(cb, BowParams{}, flann);
  for (const auto& d : images) {
    const auto v = encoder.encode(d);
    // Per-level L1 with the spm weights: the levels sum to 1/4 + 1/4 + 1/2.
    EXPECT_NEAR(std::accumulate(v.begin(), v.end(), 0.0), 1.0, 1e-5);
  }
}

TEST(BowEncoder, RejectsMismatchedPatchesAndEmptyCodebooks) {
  const auto images = sample_descriptors(3, 80, 80, 11);
  const Codebook cb = euclidean_codebook(images, 6, PatchParams{}, 12);
  const BowEncoder encoder(cb);
  const auto d12 = core::dense_centrist(centrist::testing::synthetic_scene(1, 80, 80, 3), core::DenseParams{12, 6});
  EXPECT_THROW(encoder.encode(d12), std::invalid_argument);
  EXPECT_THROW(BowEncoder(Codebook{}), std::invalid_argument);
  BowParams bad;
  bad.levels = -1;
  EXPECT_THROW(BowEncoder(cb, bad), std::invalid_argument);
  // encode_image uses the codebook's grid.
  EXPECT_EQ(encoder.encode_image(centrist::testing::synthetic_scene(2, 80, 80, 4)),
            encoder.encode(core::dense_centrist(centrist::testing::synthetic_scene(2, 80, 80, 4), cb.dense_params())));
}

}  // namespace
}  // namespace centrist::codebook
