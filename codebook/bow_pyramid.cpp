#include "codebook/bow_pyramid.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

#include "core/enum_names.hpp"
#include "core/spatial_pyramid.hpp"

namespace centrist::codebook {

CENTRIST_ENUM_NAMES(BowNormalization, bow_normalization_from_string, "BoW normalisation",
                    {BowNormalization::none, "none"}, {BowNormalization::block, "block"},
                    {BowNormalization::level, "level"}, {BowNormalization::global, "global"})

CENTRIST_ENUM_NAMES(LevelWeighting, level_weighting_from_string, "level weighting",
                    {LevelWeighting::uniform, "uniform"}, {LevelWeighting::spm, "spm"},
                    {LevelWeighting::power2, "power2"}, {LevelWeighting::libhik, "libhik"})

void BowParams::validate() const {
  if (levels < 0 || levels > 4) {
    throw std::invalid_argument("BowParams: levels must be in [0, 4], got " + std::to_string(levels));
  }
  switch (normalization) {
    case BowNormalization::none:
    case BowNormalization::block:
    case BowNormalization::level:
    case BowNormalization::global: break;
    default: throw std::invalid_argument("BowParams: invalid normalization value");
  }
  switch (weighting) {
    case LevelWeighting::uniform:
    case LevelWeighting::spm:
    case LevelWeighting::power2:
    case LevelWeighting::libhik: break;
    default: throw std::invalid_argument("BowParams: invalid weighting value");
  }
}

double level_weight(LevelWeighting weighting, int level, int top_level) {
  switch (weighting) {
    case LevelWeighting::uniform: return 1.0;
    case LevelWeighting::spm:
      return level == 0 ? std::ldexp(1.0, -top_level) : std::ldexp(1.0, -(top_level - level + 1));
    case LevelWeighting::power2: return std::ldexp(1.0, -(top_level - level));
    case LevelWeighting::libhik: return std::ldexp(1.0, level);
  }
  throw std::invalid_argument("level_weight: invalid weighting value");
}

std::size_t bow_dimension(int words, int levels) {
  if (words <= 0) throw std::invalid_argument("bow_dimension: codebook size must be positive");
  return static_cast<std::size_t>(words) * static_cast<std::size_t>(core::pyramid_block_count(levels));
}

PyramidAccumulator::PyramidAccumulator(int levels, int width, int height)
    : levels_(levels), width_(width), height_(height), block_count_(0), mask_words_(0) {
  // core::pyramid_blocks is the one definition of the layout (and checks
  // the arguments); the masks only re-index it by column and by row.
  const std::vector<core::PyramidBlock> blocks = core::pyramid_blocks(levels, width, height);
  block_count_ = static_cast<int>(blocks.size());
  mask_words_ = (block_count_ + 63) / 64;
  const auto words = static_cast<std::size_t>(mask_words_);
  x_masks_.assign(static_cast<std::size_t>(width) * words, 0);
  y_masks_.assign(static_cast<std::size_t>(height) * words, 0);
  for (int b = 0; b < block_count_; ++b) {
    const cv::Rect& r = blocks[static_cast<std::size_t>(b)].rect;
    const std::uint64_t bit = std::uint64_t{1} << (b % 64);
    const auto w = static_cast<std::size_t>(b / 64);
    for (int x = r.x; x < r.x + r.width; ++x) x_masks_[static_cast<std::size_t>(x) * words + w] |= bit;
    for (int y = r.y; y < r.y + r.height; ++y) y_masks_[static_cast<std::size_t>(y) * words + w] |= bit;
  }
}

std::vector<int> PyramidAccumulator::blocks_containing(cv::Point p) const {
  std::vector<int> out;
  if (p.x < 0 || p.y < 0 || p.x >= width_ || p.y >= height_) return out;
  const auto words = static_cast<std::size_t>(mask_words_);
  const std::uint64_t* xm = x_masks_.data() + static_cast<std::size_t>(p.x) * words;
  const std::uint64_t* ym = y_masks_.data() + static_cast<std::size_t>(p.y) * words;
  for (std::size_t w = 0; w < words; ++w) {
    for (std::uint64_t m = xm[w] & ym[w]; m != 0; m &= m - 1) {
      out.push_back(static_cast<int>(w * 64) + std::countr_zero(m));
    }
  }
  return out;
}

void PyramidAccumulator::accumulate(const int* words, const cv::Point* centres, std::size_t n, int K,
                                    float* counts) const {
  if (K <= 0) throw std::invalid_argument("PyramidAccumulator::accumulate: codebook size must be positive");
  const auto mw = static_cast<std::size_t>(mask_words_);
  const auto k_stride = static_cast<std::size_t>(K);
  for (std::size_t i = 0; i < n; ++i) {
    const int word = words[i];
    if (word < 0) {
      if (word == -1) continue;
      throw std::invalid_argument("PyramidAccumulator::accumulate: word " + std::to_string(word) + " of patch " +
                                  std::to_string(i) + " is not in [-1, " + std::to_string(K) + ")");
    }
    if (word >= K) {
      throw std::invalid_argument("PyramidAccumulator::accumulate: word " + std::to_string(word) + " of patch " +
                                  std::to_string(i) + " is not in [-1, " + std::to_string(K) + ")");
    }
    const cv::Point p = centres[i];
    if (p.x < 0 || p.y < 0 || p.x >= width_ || p.y >= height_) continue;
    const std::uint64_t* xm = x_masks_.data() + static_cast<std::size_t>(p.x) * mw;
    const std::uint64_t* ym = y_masks_.data() + static_cast<std::size_t>(p.y) * mw;
    float* at = counts + static_cast<std::size_t>(word);
    for (std::size_t w = 0; w < mw; ++w) {
      for (std::uint64_t m = xm[w] & ym[w]; m != 0; m &= m - 1) {
        const auto b = w * 64 + static_cast<std::size_t>(std::countr_zero(m));
        at[b * k_stride] += 1.0f;
      }
    }
  }
}

void normalize_pyramid(float* counts, int words, const BowParams& params) {
  params.validate();
  if (words <= 0) throw std::invalid_argument("normalize_pyramid: codebook size must be positive");
  const auto K = static_cast<std::size_t>(words);
  // Sums in double, in a fixed order: the result does not depend on
  // threads or on the SIMD width.
  auto sum_of = [&](std::size_t first_block, std::size_t blocks) {
    double s = 0.0;
    const float* v = counts + first_block * K;
    for (std::size_t i = 0; i < blocks * K; ++i) s += v[i];
    return s;
  };
  auto scale = [&](std::size_t first_block, std::size_t blocks, double factor) {
    float* v = counts + first_block * K;
    for (std::size_t i = 0; i < blocks * K; ++i) v[i] = static_cast<float>(v[i] * factor);
  };
  for (int level = 0; level <= params.levels; ++level) {
    const auto first = static_cast<std::size_t>(level == 0 ? 0 : core::pyramid_block_count(level - 1));
    const auto count = static_cast<std::size_t>(core::pyramid_block_count(level)) - first;
    const double weight = level_weight(params.weighting, level, params.levels);
    switch (params.normalization) {
      case BowNormalization::none:
      case BowNormalization::global: scale(first, count, weight); break;
      case BowNormalization::level: {
        const double s = sum_of(first, count);
        scale(first, count, s > 0.0 ? weight / s : 0.0);
        break;
      }
      case BowNormalization::block:
        for (std::size_t b = first; b < first + count; ++b) {
          const double s = sum_of(b, 1);
          scale(b, 1, s > 0.0 ? weight / s : 0.0);
        }
        break;
    }
  }
  if (params.normalization == BowNormalization::global) {
    const auto blocks = static_cast<std::size_t>(core::pyramid_block_count(params.levels));
    const double s = sum_of(0, blocks);
    if (s > 0.0) scale(0, blocks, 1.0 / s);
  }
}

std::vector<float> bow_pyramid(const std::vector<int>& words, const std::vector<cv::Point>& centres, int K,
                               int width, int height, const BowParams& params) {
  params.validate();
  if (words.size() != centres.size()) {
    throw std::invalid_argument("bow_pyramid: " + std::to_string(words.size()) + " words for " +
                                std::to_string(centres.size()) + " patch centres");
  }
  const PyramidAccumulator acc(params.levels, width, height);
  std::vector<float> v(bow_dimension(K, params.levels), 0.0f);
  acc.accumulate(words.data(), centres.data(), words.size(), K, v.data());
  normalize_pyramid(v.data(), K, params);
  return v;
}

}  // namespace centrist::codebook
