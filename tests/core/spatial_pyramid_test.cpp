#include "core/spatial_pyramid.hpp"

#include <gtest/gtest.h>

#include "support/test_support.hpp"

namespace centrist::core {
namespace {

TEST(SpatialPyramid, BlockCounts) {
  EXPECT_EQ(pyramid_block_count(0), 1);
  EXPECT_EQ(pyramid_block_count(1), 6);
  EXPECT_EQ(pyramid_block_count(2), 31);
  EXPECT_EQ(pyramid_block_count(3), 144);
  EXPECT_EQ(pyramid_blocks(2, 256, 256).size(), 31u);
}

TEST(SpatialPyramid, CoordinatesOn256x256) {
  const auto b = pyramid_blocks(2, 256, 256);
  EXPECT_EQ(b[0].rect, cv::Rect(0, 0, 256, 256));
  // Level 1: 2x2 regular then the shifted centre block.
  EXPECT_EQ(b[1].rect, cv::Rect(0, 0, 128, 128));
  EXPECT_EQ(b[2].rect, cv::Rect(128, 0, 128, 128));
  EXPECT_EQ(b[4].rect, cv::Rect(128, 128, 128, 128));
  EXPECT_TRUE(b[5].shifted);
  EXPECT_EQ(b[5].rect, cv::Rect(64, 64, 128, 128));
  // Level 2: 16 regular 64x64 blocks, then 9 shifted by 32.
  EXPECT_EQ(b[6].rect, cv::Rect(0, 0, 64, 64));
  EXPECT_EQ(b[6 + 15].rect, cv::Rect(192, 192, 64, 64));
  EXPECT_EQ(b[22].rect, cv::Rect(32, 32, 64, 64));
  EXPECT_EQ(b[30].rect, cv::Rect(160, 160, 64, 64));
  for (int i = 0; i < 31; ++i) EXPECT_EQ(b[i].level, i == 0 ? 0 : (i < 6 ? 1 : 2));
}

TEST(SpatialPyramid, NonDivisibleSizeUsesFloorBoundaries) {
  const auto b = pyramid_blocks(2, 273, 245);
  // Half-block boundaries at floor(k * 273 / 8): 0 34 68 102 136 170 204 238 273.
  EXPECT_EQ(b[6].rect, cv::Rect(0, 0, 68, 61));
  EXPECT_EQ(b[9].rect.x, 204);
  EXPECT_EQ(b[9].rect.width, 273 - 204);
  EXPECT_EQ(b[22].rect.x, 34);
  EXPECT_EQ(b[22].rect.y, 30);
}

// Every pixel lies in exactly one regular block per level and in at most
// one shifted block per level.
TEST(SpatialPyramid, PixelsLieInOneRegularAndAtMostOneShiftedBlockPerLevel) {
  for (const cv::Size size : {cv::Size(256, 256), cv::Size(273, 245), cv::Size(97, 131)}) {
    const auto blocks = pyramid_blocks(2, size.width, size.height);
    for (int y = 0; y < size.height; y += 3) {
      for (int x = 0; x < size.width; x += 5) {
        int regular[3] = {}, shifted[3] = {};
        for (int b : testing::blocks_containing(blocks, {x, y}))
          ++(blocks[static_cast<std::size_t>(b)].shifted ? shifted : regular)[blocks[static_cast<std::size_t>(b)].level];
        for (int l = 0; l < 3; ++l) {
          ASSERT_EQ(regular[l], 1) << x << "," << y << " level " << l;
          ASSERT_LE(shifted[l], 1) << x << "," << y << " level " << l;
        }
      }
    }
    EXPECT_TRUE(testing::blocks_containing(blocks, {-1, 0}).empty());
  }
}

TEST(SpatialPyramid, PointLiesInTheExpectedBlocks) {
  // (100, 100): level 0; level 1 regular (0,0) + centre; level 2 regular (1,1) + shifted (1,1).
  EXPECT_EQ(testing::blocks_containing(pyramid_blocks(2, 256, 256), {100, 100}),
            (std::vector<int>{0, 1, 5, 6 + 5, 6 + 16 + 4}));
}

TEST(SpatialPyramid, RejectsBadLevels) {
  EXPECT_THROW(pyramid_blocks(-1, 100, 100), std::invalid_argument);
  EXPECT_THROW(pyramid_blocks(7, 1000, 1000), std::invalid_argument);
  EXPECT_THROW(pyramid_blocks(3, 10, 10), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::core
