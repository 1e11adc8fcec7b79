#include "core/working_resolution.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "support/test_support.hpp"

namespace centrist::core {
namespace {

TEST(WorkingResolution, SizeKeepsTheAspectRatioAndTheArea) {
  const WorkingResolution r{256};
  EXPECT_EQ(r.size_for({256, 256}), cv::Size(256, 256));
  EXPECT_EQ(r.size_for({512, 512}), cv::Size(256, 256));
  EXPECT_EQ(r.size_for({4000, 3000}), cv::Size(296, 222));  // sqrt(12e6) = 3464.1: x 0.0739
  EXPECT_EQ(r.size_for({128, 512}), cv::Size(128, 512));    // already 256^2 pixels
  EXPECT_EQ(r.size_for({100, 25}), cv::Size(100, 25));     // smaller: never enlarged
  EXPECT_EQ(r.size_for({255, 256}), cv::Size(255, 256));
  EXPECT_EQ(WorkingResolution{}.size_for({123, 45}), cv::Size(123, 45));
}

TEST(WorkingResolution, UnchangedSizeSharesThePixelsAndOtherSizesResize) {
  const cv::Mat1b gray = testing::random_image(256, 256, 1);
  const cv::Mat1b same = WorkingResolution{256}.apply(gray);
  EXPECT_EQ(same.data, gray.data);
  const cv::Mat1b flat(400, 400, static_cast<unsigned char>(77));
  const cv::Mat1b shrunk = WorkingResolution{200}.apply(flat);
  EXPECT_EQ(shrunk.size(), cv::Size(200, 200));
  EXPECT_EQ(cv::countNonZero(shrunk != 77), 0);  // area interpolation keeps a flat image flat
  EXPECT_EQ(WorkingResolution{800}.apply(flat).data, flat.data);  // never enlarged: the pixels as they are
}

TEST(WorkingResolution, ShrinkingAveragesTheCoveredPixels) {
  cv::Mat1b checker(4, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) checker(y, x) = ((x + y) % 2) ? 200 : 100;
  const cv::Mat1b half = WorkingResolution{2}.apply(checker);
  ASSERT_EQ(half.size(), cv::Size(2, 2));
  EXPECT_EQ(cv::countNonZero(half != 150), 0);
}

TEST(WorkingResolution, MedianIsRoundedToTheGridStep) {
  EXPECT_EQ(WorkingResolution::median_of({{256, 256}}).side, 256);
  EXPECT_EQ(WorkingResolution::median_of({{300, 200}, {250, 240}, {1000, 1000}}).side, 248);  // 244.9 -> 248
  EXPECT_EQ(WorkingResolution::median_of({{100, 100}, {300, 300}}).side, 200);                 // mean of the middle two
  EXPECT_EQ(WorkingResolution::median_of({{10, 10}}).side, WorkingResolution::kMinSide);
  EXPECT_THROW((void)WorkingResolution::median_of({}), std::invalid_argument);
}

TEST(WorkingResolution, ValidatesItsSide) {
  EXPECT_NO_THROW(WorkingResolution{0}.validate());
  EXPECT_NO_THROW(WorkingResolution{32}.validate());
  EXPECT_THROW(WorkingResolution{31}.validate(), std::invalid_argument);
  EXPECT_THROW(WorkingResolution{-1}.validate(), std::invalid_argument);
  EXPECT_THROW(WorkingResolution{5000}.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::core
