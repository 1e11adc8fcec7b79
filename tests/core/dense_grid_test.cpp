#include "core/dense_grid.hpp"

#include <gtest/gtest.h>

#include "core/census_transform.hpp"
#include "support/test_support.hpp"

namespace centrist::core {
namespace {

TEST(DenseGrid, GridOf200x200Has529Patches) {
  const DenseDescriptors d = dense_centrist(testing::random_image(200, 200, 1));
  EXPECT_EQ(d.grid_cols, 23);
  EXPECT_EQ(d.grid_rows, 23);
  EXPECT_EQ(d.count(), 529u);
  EXPECT_EQ(d.histograms.size(), 529u * 256u);
  // Patch 0 covers CT [0,16) = image [1,17): centre 9; patch (r, c) steps by 8.
  EXPECT_EQ(d.centres[0], cv::Point(9, 9));
  EXPECT_EQ(d.centres[23 + 2], cv::Point(9 + 16, 9 + 8));
}

TEST(DenseGrid, EqualsNaiveOnRandomImagesOfOddSizes) {
  const DenseParams variants[] = {{16, 8}, {16, 4}, {12, 8}, {9, 3}, {16, 16}, {8, 12}};
  int seed = 0;
  for (const DenseParams& params : variants) {
    for (int size : {18, 19, 33, 57, 101}) {
      const int rows = size + seed % 5;
      const int cols = size * 2 - 1;
      const cv::Mat1b img = seed % 2 ? testing::random_image(rows, cols, seed) : testing::random_levels_image(rows, cols, 3, seed);
      ++seed;
      if (patches_along(rows, params) == 0 || patches_along(cols, params) == 0) continue;
      const DenseDescriptors fast = dense_centrist(img, params);
      const DenseDescriptors naive = dense_centrist_naive(img, params);
      ASSERT_EQ(fast.count(), naive.count());
      ASSERT_EQ(fast.histograms, naive.histograms) << params.patch_size << "/" << params.step << " " << rows << "x" << cols;
      EXPECT_EQ(fast.centres, naive.centres);
      EXPECT_EQ(fast.variances, naive.variances);
      for (std::size_t i = 0; i < fast.count(); ++i) {
        unsigned sum = 0;
        for (int b = 0; b < kCentristBins; ++b) sum += fast.row(i)[b];
        ASSERT_EQ(sum, static_cast<unsigned>(params.patch_size * params.patch_size));
      }
    }
  }
}

TEST(DenseGrid, PatchIsTheWindowAroundItsCentre) {
  // The patch's histogram equals the CENTRIST of image window [x-8, x+8).
  const cv::Mat1b img = testing::random_levels_image(60, 70, 4, 5);
  const DenseDescriptors d = dense_centrist(img);
  const cv::Mat1b ct = census_transform(img);
  for (std::size_t i = 0; i < d.count(); ++i) {
    const cv::Point c = d.centres[i];
    const Histogram256 h = centrist_histogram(ct, cv::Rect(c.x - 8 - kCensusBorder, c.y - 8 - kCensusBorder, 16, 16));
    for (int b = 0; b < 256; ++b) ASSERT_EQ(d.row(i)[b], h[b]);
  }
}

TEST(DenseGrid, VarianceOfFlatPatchIsZero) {
  cv::Mat1b img(40, 40, static_cast<unsigned char>(128));
  img(30, 30) = 0;
  const DenseDescriptors d = dense_centrist(img);
  EXPECT_FLOAT_EQ(d.variances[0], 0.0f);
  EXPECT_GT(d.variances.back(), 0.0f);
}

TEST(DenseGrid, RejectsImagesSmallerThanOnePatch) {
  EXPECT_THROW(dense_centrist(cv::Mat1b(17, 100, static_cast<unsigned char>(0))), std::invalid_argument);
  EXPECT_NO_THROW(dense_centrist(cv::Mat1b(18, 18, static_cast<unsigned char>(0))));
  EXPECT_THROW(dense_centrist(cv::Mat1b(40, 40, static_cast<unsigned char>(0)), DenseParams{16, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::core
