#include "core/pact_levels.hpp"

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "core/census_transform.hpp"
#include "core/spatial_pyramid.hpp"
#include "support/test_support.hpp"

namespace centrist::core {
namespace {

TEST(PactLevels, GeometryOfATypicalSceneImage) {
  const PactGeometry g = pact_geometry({275, 250}, 2);
  EXPECT_EQ(g.block, cv::Size(68, 62));
  EXPECT_EQ(g.crop, cv::Rect(1, 1, 272, 248));  // 3 columns and 2 rows dropped, centred
  EXPECT_EQ(g.level_size(0), cv::Size(68, 62));
  EXPECT_EQ(g.level_size(1), cv::Size(136, 124));
  EXPECT_EQ(g.level_size(2), cv::Size(272, 248));
  EXPECT_EQ(pact_geometry({256, 256}, 2).crop, cv::Rect(0, 0, 256, 256));
  EXPECT_EQ(pact_geometry({256, 256}, 0).block, cv::Size(256, 256));
}

TEST(PactLevels, TooSmallImagesAndBadLevelsThrow) {
  EXPECT_EQ(pact_min_image_side(2), 16);
  EXPECT_NO_THROW(pact_geometry({16, 16}, 2));
  EXPECT_THROW(pact_geometry({15, 40}, 2), std::invalid_argument);
  EXPECT_THROW(pact_geometry({40, 15}, 2), std::invalid_argument);
  EXPECT_THROW(pact_geometry({3, 3}, 0), std::invalid_argument);
  EXPECT_THROW(pact_geometry({400, 400}, -1), std::invalid_argument);
  EXPECT_THROW(pact_geometry({4000, 4000}, 7), std::invalid_argument);
  EXPECT_THROW(pact_level_images(cv::Mat1b(), 0), std::invalid_argument);
}

TEST(PactLevels, EveryBlockOfEveryLevelHasTheSamePixelCount) {
  for (const cv::Size size : {cv::Size(273, 245), cv::Size(256, 256), cv::Size(97, 131), cv::Size(552, 211)}) {
    for (int levels = 0; levels <= 3; ++levels) {
      const cv::Mat1b gray = testing::random_image(size.height, size.width, 1);
      const std::vector<cv::Mat1b> images = pact_level_images(gray, levels);
      const PactGeometry g = pact_geometry(size, levels);
      ASSERT_EQ(images.size(), static_cast<std::size_t>(levels) + 1);
      for (int l = 0; l <= levels; ++l) {
        const cv::Mat1b& image = images[static_cast<std::size_t>(l)];
        ASSERT_EQ(image.size(), g.level_size(l));
        int blocks_at_level = 0;
        for (const PyramidBlock& b : pyramid_blocks(l, image.cols, image.rows)) {
          if (b.level != l) continue;
          ++blocks_at_level;
          EXPECT_EQ(b.rect.size(), g.block) << size << " L=" << levels << " l=" << l << " " << b.rect;
        }
        EXPECT_EQ(blocks_at_level, (1 << l) * (1 << l) + ((1 << l) - 1) * ((1 << l) - 1));
      }
    }
  }
}

TEST(PactLevels, FinestLevelIsTheCropAndCoarserLevelsAreRoundedBoxMeans) {
  const cv::Mat1b gray = testing::random_image(101, 87, 4);
  const int levels = 3;
  const std::vector<cv::Mat1b> images = pact_level_images(gray, levels);
  const PactGeometry g = pact_geometry(gray.size(), levels);
  EXPECT_EQ(cv::norm(images[3], gray(g.crop), cv::NORM_INF), 0.0);
  for (int l = 0; l < levels; ++l) {
    const int f = 1 << (levels - l);
    const cv::Mat1b& image = images[static_cast<std::size_t>(l)];
    for (int y = 0; y < image.rows; ++y) {
      for (int x = 0; x < image.cols; ++x) {
        int sum = 0;
        for (int dy = 0; dy < f; ++dy)
          for (int dx = 0; dx < f; ++dx) sum += gray(g.crop.y + y * f + dy, g.crop.x + x * f + dx);
        const int expected = static_cast<int>(std::floor(static_cast<double>(sum) / (f * f) + 0.5));
        ASSERT_EQ(image(y, x), expected) << "level " << l << " at " << x << "," << y;
      }
    }
  }
}

// The reference: the CENTRIST of each pyramid block rectangle of each level
// image, counted on the CT of the whole level image (core functions only).
std::vector<Histogram256> reference_histograms(const cv::Mat1b& gray, int levels) {
  std::vector<Histogram256> out;
  const std::vector<cv::Mat1b> images = pact_level_images(gray, levels);
  for (int l = 0; l <= levels; ++l) {
    const cv::Mat1b& image = images[static_cast<std::size_t>(l)];
    const cv::Mat1b ct = census_transform(image);
    for (const PyramidBlock& b : pyramid_blocks(l, image.cols, image.rows)) {
      if (b.level != l) continue;
      out.push_back(centrist_histogram(ct, b.rect - cv::Point(kCensusBorder, kCensusBorder)));
    }
  }
  return out;
}

TEST(PactLevels, BlockHistogramsMatchTheCentristOfEachBlockRectangle) {
  for (int levels = 0; levels <= 3; ++levels) {
    const cv::Mat1b gray = testing::synthetic_scene(levels, 131, 157, 3);
    const std::vector<Histogram256> got = pact_block_histograms(gray, levels);
    const std::vector<Histogram256> want = reference_histograms(gray, levels);
    ASSERT_EQ(got.size(), static_cast<std::size_t>(pyramid_block_count(levels)));
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t b = 0; b < got.size(); ++b) EXPECT_EQ(got[b], want[b]) << "levels " << levels << " block " << b;
  }
}

TEST(PactLevels, BlocksCountTheirInteriorPixelsAndUseNeighboursAcrossBlockBorders) {
  // 64 x 64, L = 2: blocks are 16 x 16. An interior block counts all its 256
  // pixels (neighbours taken from adjacent blocks); a corner block 15 x 15.
  const cv::Mat1b gray = testing::random_image(64, 64, 9);
  const std::vector<Histogram256> h = pact_block_histograms(gray, 2);
  const auto total = [](const Histogram256& x) { return std::accumulate(x.begin(), x.end(), 0u); };
  EXPECT_EQ(total(h[6]), 15u * 15u);             // level 2, top-left regular block
  EXPECT_EQ(total(h[6 + 5]), 16u * 16u);         // level 2, regular block (1, 1)
  EXPECT_EQ(total(h[6 + 16 + 4]), 16u * 16u);    // level 2, central shifted block
  EXPECT_EQ(total(h[0]), 14u * 14u);             // level 0: the 16 x 16 image's interior
  // Pixel (16, 16) of level 2 is the top-left pixel of block (1, 1): its CT
  // value compares it with pixels of three other blocks.
  const unsigned char v = census_at(gray, 16, 16);
  EXPECT_GE(h[6 + 5][v], 1u);
}

TEST(PactLevels, NormalisedBlocksHaveZeroMeanAndUnitNorm) {
  const cv::Mat1b gray = testing::synthetic_scene(2, 250, 273, 5);
  const PactBlocks b = pact_blocks(gray, 2);
  ASSERT_EQ(b.count, 31);
  ASSERT_EQ(b.centrist.size(), 31u * kPactBins);
  const std::vector<Histogram256> h = pact_block_histograms(gray, 2);
  for (int k = 0; k < b.count; ++k) {
    double sum = 0, sq = 0;
    for (int i = 0; i < kPactBins; ++i) {
      sum += b.row(k)[i];
      sq += static_cast<double>(b.row(k)[i]) * b.row(k)[i];
    }
    EXPECT_NEAR(sum, 0.0, 1e-5) << k;
    EXPECT_NEAR(sq, 1.0, 1e-5) << k;
    // Proportional to the histogram minus its mean, bins 1..254.
    std::vector<float> expected(kPactBins);
    ASSERT_TRUE(pact_normalise(h[static_cast<std::size_t>(k)].data(), expected.data()));
    for (int i = 0; i < kPactBins; ++i) ASSERT_EQ(b.row(k)[i], expected[static_cast<std::size_t>(i)]);
  }
}

TEST(PactLevels, NormaliseKnownValues) {
  Histogram256 h{};
  h[0] = 1000;   // removed
  h[255] = 500;  // removed
  h[1] = 254;
  std::vector<float> out(kPactBins);
  ASSERT_TRUE(pact_normalise(h.data(), out.data()));
  // mean 1: bin 1 -> 253, the other 253 bins -> -1; norm sqrt(253 * 254).
  const double norm = std::sqrt(253.0 * 254.0);
  EXPECT_FLOAT_EQ(out[0], static_cast<float>(253.0 / norm));
  for (int i = 1; i < kPactBins; ++i) EXPECT_FLOAT_EQ(out[static_cast<std::size_t>(i)], static_cast<float>(-1.0 / norm));
  Histogram256 flat{};
  flat[255] = 70;
  flat[0] = 3;
  EXPECT_FALSE(pact_normalise(flat.data(), out.data()));
  for (float v : out) EXPECT_EQ(v, 0.0f);
}

TEST(PactLevels, FlatImageGivesZeroRowsAndItsGreyLevel) {
  const cv::Mat1b gray(100, 120, static_cast<unsigned char>(51));
  const PactBlocks b = pact_blocks(gray, 2);
  for (int k = 0; k < b.count; ++k) {
    for (int i = 0; i < kPactBins; ++i) ASSERT_EQ(b.row(k)[i], 0.0f);
    EXPECT_FLOAT_EQ(b.mean[static_cast<std::size_t>(k)], 0.2f);
    EXPECT_EQ(b.stddev[static_cast<std::size_t>(k)], 0.0f);
  }
}

TEST(PactLevels, BlockStatisticsAreThePixelMeanAndStddevOfTheBlock) {
  const cv::Mat1b gray = testing::synthetic_scene(4, 140, 170, 8);
  const int levels = 2;
  const PactBlocks b = pact_blocks(gray, levels);
  const std::vector<cv::Mat1b> images = pact_level_images(gray, levels);
  int k = 0;
  for (int l = 0; l <= levels; ++l) {
    const cv::Mat1b& image = images[static_cast<std::size_t>(l)];
    for (const PyramidBlock& block : pyramid_blocks(l, image.cols, image.rows)) {
      if (block.level != l) continue;
      cv::Scalar mean, stddev;
      cv::meanStdDev(image(block.rect), mean, stddev);
      EXPECT_NEAR(b.mean[static_cast<std::size_t>(k)], mean[0] / 255.0, 1e-6) << k;
      EXPECT_NEAR(b.stddev[static_cast<std::size_t>(k)], stddev[0] / 255.0, 1e-5) << k;
      ++k;
    }
  }
  EXPECT_EQ(k, b.count);
}

}  // namespace
}  // namespace centrist::core
