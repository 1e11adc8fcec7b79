// The fast dense CENTRIST path (core/dense_grid.cpp) against the naive loop
// on the inputs its optimisations are sensitive to: flat patches whose 256
// pixels share one census value (the narrow cell counts must widen before
// the last sum), wide rows processed in blocks with an overlapping last
// block, extreme pixel values for the moment sums, and every count-width
// combination of the patch/step grid.
#include "core/dense_grid.hpp"

#include <gtest/gtest.h>

#include "core/census_transform.hpp"
#include "support/test_support.hpp"

namespace centrist::core {
namespace {

void expect_same(const DenseDescriptors& fast, const DenseDescriptors& naive, const std::string& what) {
  ASSERT_EQ(fast.count(), naive.count()) << what;
  ASSERT_EQ(fast.histograms.size(), naive.histograms.size()) << what;
  for (std::size_t i = 0; i < fast.histograms.size(); ++i)
    ASSERT_EQ(fast.histograms[i], naive.histograms[i]) << what << ": patch " << i / 256 << " bin " << i % 256;
  EXPECT_EQ(fast.variances, naive.variances) << what;
  EXPECT_EQ(fast.centres, naive.centres) << what;
}

TEST(DenseGridFastPath, FlatImageCountsAll256PixelsInBin255) {
  // Ties give 1 bits: a flat image is census 255 everywhere, 256 per patch
  // (one more than a uint8 count holds).
  const cv::Mat1b flat(90, 150, static_cast<unsigned char>(77));
  const DenseDescriptors d = dense_centrist(flat);
  ASSERT_GT(d.count(), 0u);
  for (std::size_t i = 0; i < d.count(); ++i) {
    ASSERT_EQ(d.row(i)[255], 256) << "patch " << i;
    EXPECT_EQ(d.variances[i], 0.0f);
  }
  expect_same(d, dense_centrist_naive(flat), "flat");
}

TEST(DenseGridFastPath, ExtremePixelValuesGiveExactVariances) {
  // A 0/255 checkerboard: every 16x16 patch holds 128 of each, so the mean
  // is 127.5 and the variance 127.5^2 exactly.
  cv::Mat1b board(66, 130);
  for (int y = 0; y < board.rows; ++y)
    for (int x = 0; x < board.cols; ++x) board(y, x) = static_cast<unsigned char>((x + y) % 2 ? 255 : 0);
  const DenseDescriptors d = dense_centrist(board);
  for (std::size_t i = 0; i < d.count(); ++i) ASSERT_EQ(d.variances[i], 16256.25f) << "patch " << i;
  expect_same(d, dense_centrist_naive(board), "checkerboard");
  const cv::Mat1b white(40, 200, static_cast<unsigned char>(255));
  expect_same(dense_centrist(white), dense_centrist_naive(white), "all 255");
}

TEST(DenseGridFastPath, WideScenesEqualNaive) {
  // Widths around the 64-pixel census blocks and the 8-cell moment blocks
  // (cell rows of 4..40 cells, most not a multiple of 8), on scenes with
  // flat regions, stripes and edges.
  int seed = 0;
  for (int cols : {66, 81, 130, 131, 200, 293, 330}) {
    for (int kind = 0; kind < 5; ++kind) {
      const cv::Mat1b img = testing::synthetic_scene(kind, 50 + seed % 23, cols, static_cast<std::uint64_t>(seed));
      ++seed;
      expect_same(dense_centrist(img), dense_centrist_naive(img),
                  "scene " + std::to_string(kind) + " width " + std::to_string(cols));
    }
  }
}

TEST(DenseGridFastPath, EveryCountWidthEqualsNaive) {
  // uint8 cells and sums (16/8, 12/4, 8/12, 15/15, 2/1, 17/1), uint8 cells
  // with uint16 sums (30/15, 24/12: cell^2 <= 255 < patch*cell), uint16
  // cells (16/16, 32/16, 20/20, 255/85), and steps larger than the patch.
  const DenseParams grids[] = {{16, 8}, {12, 4}, {8, 12}, {15, 15}, {30, 15}, {24, 12}, {16, 16},
                               {32, 16}, {20, 20}, {16, 24}, {2, 1}, {17, 1}, {255, 85}};
  int seed = 100;
  for (const DenseParams& params : grids) {
    // Step-1 grids have a patch per pixel: keep those images small.
    for (int side : {params.patch_size + 2, params.patch_size + 45, params.step >= 4 ? 300 : 64}) {
      const cv::Mat1b img = (seed % 2) ? testing::random_levels_image(side, side + 7, 2, static_cast<std::uint64_t>(seed))
                                       : testing::synthetic_scene(seed % 5, side, side + 7, static_cast<std::uint64_t>(seed));
      ++seed;
      if (patches_along(img.rows, params) == 0 || patches_along(img.cols, params) == 0) continue;
      expect_same(dense_centrist(img, params), dense_centrist_naive(img, params),
                  std::to_string(params.patch_size) + "/" + std::to_string(params.step) + " at " +
                      std::to_string(img.cols) + "x" + std::to_string(img.rows));
    }
  }
}

TEST(DenseGridFastPath, RegionOfInterestInputEqualsContiguousCopy) {
  // A sub-image view has a row stride larger than its width.
  const cv::Mat1b big = testing::synthetic_scene(2, 120, 260, 9);
  const cv::Mat1b view = big(cv::Rect(13, 7, 181, 97));
  ASSERT_FALSE(view.isContinuous());
  expect_same(dense_centrist(view), dense_centrist(view.clone()), "view vs copy");
  expect_same(dense_centrist(view), dense_centrist_naive(view), "view vs naive");
}

}  // namespace
}  // namespace centrist::core
