#include "codebook/bow_pyramid.hpp"

#include <gtest/gtest.h>

#include <numeric>

#include "core/random.hpp"
#include "core/spatial_pyramid.hpp"
#include "support/test_support.hpp"

namespace centrist::codebook {
namespace {

TEST(BowPyramid, NamesRoundTrip) {
  for (auto n : {BowNormalization::none, BowNormalization::block, BowNormalization::level, BowNormalization::global}) {
    EXPECT_EQ(bow_normalization_from_string(to_string(n)), n);
  }
  for (auto w : {LevelWeighting::uniform, LevelWeighting::spm, LevelWeighting::power2, LevelWeighting::libhik}) {
    EXPECT_EQ(level_weighting_from_string(to_string(w)), w);
  }
  EXPECT_THROW(bow_normalization_from_string("l2"), std::invalid_argument);
  EXPECT_THROW(level_weighting_from_string(""), std::invalid_argument);
}

TEST(BowPyramid, LevelWeights) {
  // Lazebnik et al. 2006 for L = 2: 1/4, 1/4, 1/2.
  EXPECT_DOUBLE_EQ(level_weight(LevelWeighting::spm, 0, 2), 0.25);
  EXPECT_DOUBLE_EQ(level_weight(LevelWeighting::spm, 1, 2), 0.25);
  EXPECT_DOUBLE_EQ(level_weight(LevelWeighting::spm, 2, 2), 0.5);
  EXPECT_DOUBLE_EQ(level_weight(LevelWeighting::power2, 0, 2), 0.25);
  EXPECT_DOUBLE_EQ(level_weight(LevelWeighting::power2, 1, 2), 0.5);
  EXPECT_DOUBLE_EQ(level_weight(LevelWeighting::power2, 2, 2), 1.0);
  EXPECT_DOUBLE_EQ(level_weight(LevelWeighting::libhik, 0, 2), 1.0);  // libHIK: ratio 2 per level
  EXPECT_DOUBLE_EQ(level_weight(LevelWeighting::libhik, 1, 2), 2.0);
  EXPECT_DOUBLE_EQ(level_weight(LevelWeighting::libhik, 2, 2), 4.0);
  EXPECT_DOUBLE_EQ(level_weight(LevelWeighting::spm, 0, 0), 1.0);
  EXPECT_DOUBLE_EQ(level_weight(LevelWeighting::uniform, 1, 3), 1.0);
}

TEST(BowPyramid, DimensionIsWordsTimesBlocks) {
  EXPECT_EQ(bow_dimension(200, 2), 6200u);
  EXPECT_EQ(bow_dimension(200, 0), 200u);
  EXPECT_EQ(bow_dimension(10, 3), 1440u);
  EXPECT_THROW(bow_dimension(0, 2), std::invalid_argument);
  BowParams bad;
  bad.levels = 5;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(BowPyramid, KnownPositionsLandInTheExpectedBlocks) {
  const PyramidAccumulator acc(2, 256, 256);
  ASSERT_EQ(acc.block_count(), 31);
  // The first patch centre of the dense grid: whole image, top-left level-1
  // block, top-left level-2 block; no shifted block starts before 32 / 64.
  EXPECT_EQ(acc.blocks_containing({9, 9}), (std::vector<int>{0, 1, 6}));
  // The image centre: level-1 block (1,1) = 4 and the shifted centre block 5;
  // level-2 regular block (2,2) = 6 + 10 and shifted block (1,1) = 22 + 4.
  EXPECT_EQ(acc.blocks_containing({128, 128}), (std::vector<int>{0, 4, 5, 16, 26}));
  // (40, 200): level 1 bottom-left (3); level 2 regular (row 3, col 0) = 18,
  // shifted blocks [32, 96) x [160, 224): (row 2, col 0) = 22 + 6 = 28.
  EXPECT_EQ(acc.blocks_containing({40, 200}), (std::vector<int>{0, 3, 18, 28}));
  EXPECT_TRUE(acc.blocks_containing({256, 3}).empty());
  EXPECT_TRUE(acc.blocks_containing({-1, 3}).empty());
}

TEST(BowPyramid, AgreesWithThePyramidRectangles) {
  for (const int levels : {0, 1, 2, 3}) {
    for (const cv::Size size : {cv::Size(256, 256), cv::Size(273, 245), cv::Size(97, 131), cv::Size(552, 200)}) {
      const PyramidAccumulator acc(levels, size.width, size.height);
      const std::vector<core::PyramidBlock> blocks = core::pyramid_blocks(levels, size.width, size.height);
      ASSERT_EQ(acc.block_count(), static_cast<int>(blocks.size()));
      for (int y = -1; y <= size.height; y += 2) {
        for (int x = -1; x <= size.width; x += 3) {
          ASSERT_EQ(acc.blocks_containing({x, y}), testing::blocks_containing(blocks, {x, y}))
              << levels << " " << size << " at " << x << "," << y;
        }
      }
    }
  }
}

// Random words on the dense grid of a width x height image.
struct Patches {
  std::vector<int> words;
  std::vector<cv::Point> centres;
};
Patches grid_patches(int width, int height, int K, std::uint64_t seed, bool with_excluded) {
  Patches p;
  core::Rng rng(seed);
  for (int y = 9; y + 8 <= height - 1; y += 8) {
    for (int x = 9; x + 8 <= width - 1; x += 8) {
      p.centres.emplace_back(x, y);
      const bool excluded = with_excluded && rng.below(5) == 0;
      p.words.push_back(excluded ? -1 : static_cast<int>(rng.below(static_cast<std::uint64_t>(K))));
    }
  }
  return p;
}

// Unnormalised counts with the given level weights.
BowParams raw_counts(LevelWeighting weighting) {
  BowParams p;
  p.normalization = BowNormalization::none;
  p.weighting = weighting;
  return p;
}

TEST(BowPyramid, RawCountsPerBlockAreThePatchesInsideIt) {
  const int K = 7, W = 273, H = 245;
  const Patches p = grid_patches(W, H, K, 3, true);
  const std::vector<float> v = bow_pyramid(p.words, p.centres, K, W, H, raw_counts(LevelWeighting::uniform));
  ASSERT_EQ(v.size(), bow_dimension(K, 2));
  const auto blocks = core::pyramid_blocks(2, W, H);
  std::size_t valid = 0;
  for (int w : p.words) valid += w >= 0 ? 1 : 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    std::vector<float> expected(K, 0.0f);
    for (std::size_t i = 0; i < p.words.size(); ++i) {
      if (p.words[i] >= 0 && blocks[b].rect.contains(p.centres[i])) expected[static_cast<std::size_t>(p.words[i])] += 1;
    }
    for (int k = 0; k < K; ++k) ASSERT_EQ(v[b * K + static_cast<std::size_t>(k)], expected[static_cast<std::size_t>(k)]) << b;
  }
  // Level 0 holds every valid patch once; the regular blocks of each level
  // partition the image, so they hold every valid patch once too.
  EXPECT_EQ(std::accumulate(v.begin(), v.begin() + K, 0.0f), static_cast<float>(valid));
  for (int level = 1; level <= 2; ++level) {
    const int first = core::pyramid_block_count(level - 1);
    const int regular = 1 << (2 * level);
    const float sum = std::accumulate(v.begin() + first * K, v.begin() + (first + regular) * K, 0.0f);
    EXPECT_EQ(sum, static_cast<float>(valid)) << level;
  }
}

// libHIK's weighting on raw counts (the paper protocol's pyramid): each
// block's counts times 2^level, exactly (powers of two).
TEST(BowPyramid, LibhikWeightingDoublesTheCountsPerLevel) {
  const int K = 7, W = 273, H = 245;
  const Patches p = grid_patches(W, H, K, 3, true);
  const std::vector<float> counts = bow_pyramid(p.words, p.centres, K, W, H, raw_counts(LevelWeighting::uniform));
  const std::vector<float> weighted = bow_pyramid(p.words, p.centres, K, W, H, raw_counts(LevelWeighting::libhik));
  const auto blocks = core::pyramid_blocks(2, W, H);
  ASSERT_EQ(weighted.size(), blocks.size() * K);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const float factor = static_cast<float>(1 << blocks[b].level);
    for (int k = 0; k < K; ++k) {
      const std::size_t i = b * K + static_cast<std::size_t>(k);
      ASSERT_EQ(weighted[i], factor * counts[i]) << "block " << b << " word " << k;
    }
  }
}

TEST(BowPyramid, NormalisationsSumAsDocumented) {
  const int K = 5, W = 200, H = 160;
  const Patches p = grid_patches(W, H, K, 11, false);
  BowParams params;
  params.weighting = LevelWeighting::spm;
  auto level_sum = [&](const std::vector<float>& v, int level) {
    const int first = level == 0 ? 0 : core::pyramid_block_count(level - 1);
    const int last = core::pyramid_block_count(level);
    double s = 0;
    for (int i = first * K; i < last * K; ++i) s += v[static_cast<std::size_t>(i)];
    return s;
  };
  params.normalization = BowNormalization::level;
  const auto by_level = bow_pyramid(p.words, p.centres, K, W, H, params);
  for (int l = 0; l <= 2; ++l) EXPECT_NEAR(level_sum(by_level, l), level_weight(params.weighting, l, 2), 1e-6);

  params.normalization = BowNormalization::block;
  const auto by_block = bow_pyramid(p.words, p.centres, K, W, H, params);
  const auto blocks = core::pyramid_blocks(2, W, H);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    double s = 0;
    for (int k = 0; k < K; ++k) s += by_block[b * K + static_cast<std::size_t>(k)];
    EXPECT_NEAR(s, level_weight(params.weighting, blocks[b].level, 2), 1e-6) << b;
  }

  params.normalization = BowNormalization::global;
  const auto global = bow_pyramid(p.words, p.centres, K, W, H, params);
  EXPECT_NEAR(std::accumulate(global.begin(), global.end(), 0.0), 1.0, 1e-6);

  params.normalization = BowNormalization::none;
  BowParams raw = params;
  raw.weighting = LevelWeighting::uniform;
  const auto weighted = bow_pyramid(p.words, p.centres, K, W, H, params);
  const auto counts = bow_pyramid(p.words, p.centres, K, W, H, raw);
  for (std::size_t b = 0; b < blocks.size(); ++b)
    for (int k = 0; k < K; ++k)
      EXPECT_FLOAT_EQ(weighted[b * K + static_cast<std::size_t>(k)],
                      static_cast<float>(counts[b * K + static_cast<std::size_t>(k)] * level_weight(params.weighting, blocks[b].level, 2)));
}

TEST(BowPyramid, EmptyImageStaysZeroAndBadWordsThrow) {
  BowParams params;
  const std::vector<int> none(3, -1);
  const std::vector<cv::Point> c = {{10, 10}, {20, 20}, {30, 30}};
  for (auto n : {BowNormalization::none, BowNormalization::block, BowNormalization::level, BowNormalization::global}) {
    params.normalization = n;
    const auto v = bow_pyramid(none, c, 4, 64, 64, params);
    for (float x : v) ASSERT_EQ(x, 0.0f);
  }
  EXPECT_THROW(bow_pyramid({0, 4, 1}, c, 4, 64, 64), std::invalid_argument);
  EXPECT_THROW(bow_pyramid({0, -2, 1}, c, 4, 64, 64), std::invalid_argument);
  EXPECT_THROW(bow_pyramid({0, 1}, c, 4, 64, 64), std::invalid_argument);
  EXPECT_THROW(PyramidAccumulator(2, 7, 64), std::invalid_argument);  // smaller than 2^(L+1)
}

}  // namespace
}  // namespace centrist::codebook
