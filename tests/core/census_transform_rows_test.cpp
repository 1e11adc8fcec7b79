// The census transform's row kernel works in 64-pixel blocks (16 below 64,
// single pixels below 16) whose last block overlaps the previous one: every
// output width from 1 to 200 must equal the plain definition everywhere.
#include "core/census_transform.hpp"

#include <gtest/gtest.h>

#include "support/test_support.hpp"

namespace centrist::core {
namespace {

TEST(CensusTransformRows, EveryWidthMatchesPlainDefinition) {
  for (int cols = 3; cols <= 202; ++cols) {
    const cv::Mat1b img = cols % 2 ? testing::random_image(5, cols, static_cast<std::uint64_t>(cols))
                                   : testing::random_levels_image(5, cols, 3, static_cast<std::uint64_t>(cols));
    const cv::Mat1b ct = census_transform(img);
    ASSERT_EQ(ct.cols, cols - 2);
    for (int y = 1; y + 1 < img.rows; ++y)
      for (int x = 1; x + 1 < cols; ++x) ASSERT_EQ(ct(y - 1, x - 1), census_at(img, y, x)) << cols << ": " << y << "," << x;
  }
}

TEST(CensusTransformRows, RegionOfInterestInputMatches) {
  const cv::Mat1b big = testing::random_levels_image(40, 300, 4, 3);
  const cv::Mat1b view = big(cv::Rect(5, 3, 211, 30));
  const cv::Mat1b ct = census_transform(view);
  for (int y = 1; y + 1 < view.rows; ++y)
    for (int x = 1; x + 1 < view.cols; ++x) ASSERT_EQ(ct(y - 1, x - 1), census_at(view, y, x));
}

}  // namespace
}  // namespace centrist::core
