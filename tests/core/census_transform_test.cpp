#include "core/census_transform.hpp"

#include <gtest/gtest.h>

#include "core/centrist.hpp"
#include "support/test_support.hpp"

namespace centrist::core {
namespace {

TEST(CensusTransform, PaperExampleIs214) {
  // Wu & Rehg eq. 1: [32 64 96; 32 64 96; 32 32 96] -> 11010110b = 214.
  cv::Mat1b img = (cv::Mat1b(3, 3) << 32, 64, 96, 32, 64, 96, 32, 32, 96);
  const cv::Mat1b ct = census_transform(img);
  ASSERT_EQ(ct.rows, 1);
  ASSERT_EQ(ct.cols, 1);
  EXPECT_EQ(ct(0, 0), 214);
  EXPECT_EQ(census_at(img, 1, 1), 214);
}

TEST(CensusTransform, EachNeighbourSetsExactlyItsOwnBit) {
  // Centre 100, all neighbours 200 (centre smaller: all bits 0); lowering one
  // neighbour below the centre sets exactly that neighbour's bit.
  const int dy[8] = {0, 0, 0, 1, 1, 2, 2, 2};
  const int dx[8] = {0, 1, 2, 0, 2, 0, 1, 2};
  for (int k = 0; k < 8; ++k) {
    cv::Mat1b img(3, 3, static_cast<unsigned char>(200));
    img(1, 1) = 100;
    EXPECT_EQ(census_transform(img)(0, 0), 0);
    img(dy[k], dx[k]) = 50;
    EXPECT_EQ(census_transform(img)(0, 0), 0x80 >> k) << "neighbour " << k;
  }
}

TEST(CensusTransform, TiesGiveOne) {
  cv::Mat1b flat(3, 3, static_cast<unsigned char>(77));
  EXPECT_EQ(census_transform(flat)(0, 0), 255);
}

TEST(CensusTransform, BorderPixelsAreExcluded) {
  const cv::Mat1b img = testing::random_image(7, 11, 3);
  const cv::Mat1b ct = census_transform(img);
  EXPECT_EQ(ct.rows, 5);
  EXPECT_EQ(ct.cols, 9);
  const Histogram256 h = centrist_histogram(ct, cv::Rect(0, 0, ct.cols, ct.rows));
  std::uint64_t total = 0;
  for (auto v : h) total += v;
  EXPECT_EQ(total, 5u * 9u);
}

TEST(CensusTransform, MatchesPlainDefinitionOnRandomImages) {
  for (int seed = 0; seed < 20; ++seed) {
    const int rows = 3 + seed * 7 % 41;
    const int cols = 3 + seed * 13 % 67;
    const cv::Mat1b img = seed % 2 ? testing::random_image(rows, cols, seed) : testing::random_levels_image(rows, cols, 3, seed);
    const cv::Mat1b ct = census_transform(img);
    for (int y = 1; y + 1 < rows; ++y)
      for (int x = 1; x + 1 < cols; ++x) ASSERT_EQ(ct(y - 1, x - 1), census_at(img, y, x)) << y << "," << x;
  }
}

TEST(CensusTransform, LargeImageParallelPathMatches) {
  const cv::Mat1b img = testing::random_levels_image(1100, 1030, 5, 99);
  const cv::Mat1b ct = census_transform(img);
  for (int y = 1; y + 1 < img.rows; y += 37)
    for (int x = 1; x + 1 < img.cols; x += 3) ASSERT_EQ(ct(y - 1, x - 1), census_at(img, y, x));
}

// SPEC 1 / paper eq. 2: #(bit 0x08 set) >= #(bit 0x10 unset), with equality
// when there are no ties. Bit 0x08 compares p with its right neighbour, bit
// 0x10 with its left one, so the same pixel pairs are counted from both ends.
TEST(CensusTransform, PaperEquation2HoldsOnRandomImages) {
  for (int seed = 0; seed < 200; ++seed) {
    const int rows = 3 + seed % 30;
    const int cols = 3 + (seed * 7) % 30;
    const bool ties = seed % 2 == 0;
    const cv::Mat1b img = ties ? testing::random_levels_image(rows, cols, 4, seed) : testing::random_image(rows, cols, seed);
    const cv::Mat1b ct = census_transform(img);
    // Count over the interior columns where both pixels of a pair have CT values.
    long right_set = 0, left_unset = 0;
    for (int y = 0; y < ct.rows; ++y) {
      for (int x = 0; x < ct.cols; ++x) {
        if (x + 1 < ct.cols && (ct(y, x) & 0x08)) ++right_set;
        if (x > 0 && !(ct(y, x) & 0x10)) ++left_unset;
      }
    }
    EXPECT_GE(right_set, left_unset) << "seed " << seed;
    // Without ties p >= q and q < p are the same event.
    bool has_tie = false;
    for (int y = 1; y + 1 < rows && !has_tie; ++y)
      for (int x = 1; x + 2 < cols; ++x) has_tie |= img(y, x) == img(y, x + 1);
    if (!has_tie) {
      EXPECT_EQ(right_set, left_unset) << "seed " << seed;
    }
  }
}

TEST(CensusTransform, RejectsTinyImages) {
  EXPECT_THROW(census_transform(cv::Mat1b(2, 5, static_cast<unsigned char>(0))), std::invalid_argument);
}

TEST(Sobel, FlatImageIsZeroAndEdgeReaches255) {
  cv::Mat1b flat(20, 20, static_cast<unsigned char>(90));
  EXPECT_EQ(cv::countNonZero(sobel_magnitude(flat)), 0);
  cv::Mat1b edge(20, 20, static_cast<unsigned char>(0));
  edge.colRange(10, 20).setTo(200);
  double max_value = 0;
  cv::minMaxLoc(sobel_magnitude(edge), nullptr, &max_value);
  EXPECT_EQ(max_value, 255.0);
}

}  // namespace
}  // namespace centrist::core
