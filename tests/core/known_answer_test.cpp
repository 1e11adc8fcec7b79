// Known answers derived by hand, independent of the implementation: the
// dense patch histograms of a tiny image and the Sobel magnitude of a ramp.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/centrist.hpp"
#include "core/dense_grid.hpp"

namespace centrist::core {
namespace {

// A 6 x 4 image whose four rows are 10 10 12 20 20 20. Census transform
// (bit 1 when the centre >= the neighbour; 0x80 0x40 0x20 / 0x10 . 0x08 /
// 0x04 0x02 0x01) of the interior pixels, column by column:
//   x = 1 (10; left 10, right 12): all but the right column: 0x80 + 0x40 + 0x10 + 0x04 + 0x02 = 214
//   x = 2 (12; left 10, right 20): the same, 214
//   x = 3 (20; left 12, right 20): every bit, 255
//   x = 4 (20; left 20, right 20): 255
// so the 4 x 2 CT image is [214 214 255 255] in both rows. 2 x 2 patches
// every 2 CT pixels: patch 0 = CT columns 0-1 (four 214s), patch 1 = CT
// columns 2-3 (four 255s). Centres (1 + c * 2 + 1, 1 + 0 + 1) = (2, 2) and
// (4, 2). Variances of the image pixels under them (image columns 1-2:
// 10, 12, 10, 12 -> mean 11, variance 1; columns 3-4: all 20 -> 0).
TEST(KnownAnswer, DensePatchHistogramsOfATinyImage) {
  cv::Mat1b gray(4, 6);
  for (int y = 0; y < 4; ++y) {
    const unsigned char row[6] = {10, 10, 12, 20, 20, 20};
    for (int x = 0; x < 6; ++x) gray(y, x) = row[x];
  }
  DenseParams params;
  params.patch_size = 2;
  params.step = 2;
  for (const DenseDescriptors& d : {dense_centrist(gray, params), dense_centrist_naive(gray, params)}) {
    ASSERT_EQ(d.count(), 2u);
    EXPECT_EQ(d.grid_cols, 2);
    EXPECT_EQ(d.grid_rows, 1);
    for (int bin = 0; bin < 256; ++bin) {
      EXPECT_EQ(d.row(0)[bin], bin == 214 ? 4 : 0) << "patch 0, bin " << bin;
      EXPECT_EQ(d.row(1)[bin], bin == 255 ? 4 : 0) << "patch 1, bin " << bin;
    }
    EXPECT_EQ(d.centres[0], cv::Point(2, 2));
    EXPECT_EQ(d.centres[1], cv::Point(4, 2));
    EXPECT_FLOAT_EQ(d.variances[0], 1.0f);
    EXPECT_FLOAT_EQ(d.variances[1], 0.0f);
  }
}

// The ramp I(x, y) = 3x + 4y on 8 x 6 pixels. 3x3 Sobel: gx = 4 (I(x+1) -
// I(x-1)) summed with weights 1 2 1, gy likewise. Inside: gx = 4 * 2 * 3 = 24,
// gy = 4 * 2 * 4 = 32, magnitude 40, the maximum, so the scale is 255 / 40.
// Left and right columns (replicated border, not corners): the x difference
// spans one pixel, gx = 12, gy = 32, magnitude sqrt(1168) = 34.18 -> 217.87
// -> 218. Top and bottom rows: gx = 24, gy = 16, sqrt(832) = 28.84 -> 183.88
// -> 184. (Corners: magnitude 20 -> 127.5, a rounding tie, not checked.)
TEST(KnownAnswer, SobelMagnitudeOfARamp) {
  cv::Mat1b ramp(6, 8);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 8; ++x) ramp(y, x) = static_cast<unsigned char>(3 * x + 4 * y);
  const cv::Mat1b s = sobel_magnitude(ramp);
  ASSERT_EQ(s.size(), ramp.size());
  for (int y = 0; y < 6; ++y) {
    for (int x = 0; x < 8; ++x) {
      const bool edge_x = x == 0 || x == 7, edge_y = y == 0 || y == 5;
      if (edge_x && edge_y) continue;
      const int expected = edge_x ? 218 : edge_y ? 184 : 255;
      EXPECT_EQ(s(y, x), expected) << "(" << x << ", " << y << ")";
    }
  }
}

}  // namespace
}  // namespace centrist::core
