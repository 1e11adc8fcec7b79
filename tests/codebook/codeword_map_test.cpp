#include "codebook/codeword_map.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <set>

#include "bow_test_util.hpp"
#include "codebook/codeword_map_render.hpp"
#include "core/census_transform.hpp"

namespace centrist::codebook {
namespace {

using testing::euclidean_codebook;
using testing::hik_codebook;
using testing::sample_descriptors;

std::vector<Codebook> codebooks() {
  const auto images = sample_descriptors(5, 96, 120, 21);
  PatchParams sqrt_params;
  sqrt_params.normalization = PatchNormalization::sqrt;
  PatchParams raw;
  raw.normalization = PatchNormalization::none;
  raw.min_variance = 0.0f;
  PatchParams coarse;  // few distinct values: many bins keep their value when the window slides
  coarse.scale = 16;
  return {euclidean_codebook(images, 24, PatchParams{}, 1), hik_codebook(images, 24, PatchParams{}, 2),
          euclidean_codebook(images, 17, sqrt_params, 3), euclidean_codebook(images, 8, raw, 4),
          hik_codebook(images, 5, raw, 5), hik_codebook(images, 30, coarse, 6)};
}

TEST(CodewordMap, EqualsBruteForceAtSampledPixels) {
  const cv::Mat1b images[] = {centrist::testing::synthetic_scene(2, 83, 97, 3),
                              centrist::testing::random_levels_image(70, 64, 4, 4),
                              centrist::testing::synthetic_scene(4, 64, 90, 5)};
  core::Rng rng(7);
  for (const Codebook& cb : codebooks()) {
    const CodewordMapper mapper(cb);
    for (const cv::Mat1b& gray : images) {
      const cv::Mat1b ct = core::census_transform(gray);
      const cv::Mat1i map = mapper.map(gray);
      ASSERT_EQ(map.size(), gray.size());
      for (int s = 0; s < 300; ++s) {
        const cv::Point p(static_cast<int>(rng.below(static_cast<std::uint64_t>(gray.cols))),
                          static_cast<int>(rng.below(static_cast<std::uint64_t>(gray.rows))));
        ASSERT_EQ(map(p), codeword_at(cb, gray, ct, p))
            << to_string(cb.kernel()) << "/" << to_string(cb.patch_params().normalization) << " at " << p;
      }
    }
  }
}

TEST(CodewordMap, WholeMapEqualsNaiveMap) {
  const cv::Mat1b gray = centrist::testing::synthetic_scene(1, 48, 57, 8);
  for (const Codebook& cb : codebooks()) {
    CodewordMapStats stats;
    const cv::Mat1i fast = CodewordMapper(cb).map(gray, &stats);
    const cv::Mat1i naive = codeword_map_naive(cb, gray);
    ASSERT_EQ(cv::countNonZero(fast != naive), 0) << to_string(cb.kernel());
    EXPECT_EQ(stats.windows, static_cast<std::size_t>((48 - 17) * (57 - 17)));
  }
}

TEST(CodewordMap, WindowsLeavingTheImageAreOutside) {
  const auto cb = codebooks().front();
  const cv::Mat1b gray = centrist::testing::random_image(40, 50, 9);
  const cv::Mat1i map = CodewordMapper(cb).map(gray);
  // Window [x-8, x+8) must lie in the CT pixels [1, W-1): 9 <= x <= W-9.
  for (int y = 0; y < gray.rows; ++y) {
    for (int x = 0; x < gray.cols; ++x) {
      const bool inside = x >= 9 && x <= gray.cols - 9 && y >= 9 && y <= gray.rows - 9;
      ASSERT_EQ(map(y, x) == kMapOutside, !inside) << x << "," << y;
    }
  }
  // Too small for any window: all outside.
  const cv::Mat1i tiny = CodewordMapper(cb).map(centrist::testing::random_image(17, 30, 1));
  EXPECT_EQ(cv::countNonZero(tiny != kMapOutside), 0);
}

TEST(CodewordMap, UniformWindowsAreExcludedLikePatches) {
  const auto cb = codebooks().front();  // min_variance 5 (libHIK)
  cv::Mat1b gray = centrist::testing::random_image(60, 60, 10);
  gray(cv::Rect(0, 0, 30, 60)).setTo(100);  // a flat left half
  const cv::Mat1i map = CodewordMapper(cb).map(gray);
  EXPECT_EQ(map(30, 12), kMapExcluded);
  EXPECT_GE(map(30, 50), 0);
  const cv::Mat1b ct = core::census_transform(gray);
  for (int x = 9; x <= 51; ++x) ASSERT_EQ(map(30, x), codeword_at(cb, gray, ct, {x, 30})) << x;
}

TEST(CodewordMap, DoesNotDependOnThreads) {
  const auto cb = codebooks()[1];
  const cv::Mat1b gray = centrist::testing::synthetic_scene(3, 120, 100, 11);
  const CodewordMapper mapper(cb);
  cv::Mat1i one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = mapper.map(gray);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = mapper.map(gray);
  }
  EXPECT_EQ(cv::countNonZero(one != two), 0);
}

TEST(CodewordMapRender, ColoursAreFixedDistinctAndNotNeutral) {
  EXPECT_EQ(codeword_colour(0), codeword_colour(0));
  std::set<std::tuple<int, int, int>> seen;
  for (int k = 0; k < 256; ++k) {
    const cv::Vec3b c = codeword_colour(k);
    seen.insert({c[0], c[1], c[2]});
    const int spread = std::max({c[0], c[1], c[2]}) - std::min({c[0], c[1], c[2]});
    EXPECT_GT(spread, 40) << k;  // saturated: never one of the neutral greys
  }
  EXPECT_GT(seen.size(), 250u);
  EXPECT_THROW(codeword_colour(-1), std::invalid_argument);
  cv::Mat1i words(2, 3);
  words << 0, 5, kMapOutside, kMapExcluded, 5, 0;
  const cv::Mat3b bgr = render_codeword_map(words);
  EXPECT_EQ(bgr(0, 0), codeword_colour(0));
  EXPECT_EQ(bgr(0, 1), codeword_colour(5));
  EXPECT_EQ(bgr(0, 2), outside_colour());
  EXPECT_EQ(bgr(1, 0), excluded_colour());
  const auto top = most_frequent_codewords(words, 6, 1);
  ASSERT_EQ(top.size(), 1u);
  EXPECT_EQ(top[0].word, 0);  // tie between 0 and 5: lower index first
  EXPECT_EQ(top[0].pixels, 2u);
  EXPECT_DOUBLE_EQ(top[0].fraction, 0.5);
  EXPECT_THROW(most_frequent_codewords(words, 5, 3), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::codebook
