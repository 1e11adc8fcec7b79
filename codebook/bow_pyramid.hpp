// Spatial pyramid of codeword histograms (bag of visual words, Wu & Rehg
// section VI / SPEC 4, on the 31-block layout of core/spatial_pyramid.hpp,
// SPEC 2): every patch counts, at its codeword, in every block that contains
// its centre (the shifted blocks overlap the regular ones, so a patch counts
// in 3 to 5 blocks at level 2). The counts are then weighted per level and
// normalised (BowParams).
//
//   PyramidAccumulator acc(2, d.image_width, d.image_height);
//   std::vector<float> v(bow_dimension(K, 2), 0.0f);
//   acc.accumulate(words.data(), d.centres.data(), d.count(), K, v.data());
//   normalize_pyramid(v.data(), K, BowParams{});       // 6200 values for K = 200
//
// Layout: block-major, v[b * K + k] is codeword k in block b, blocks in
// core::pyramid_blocks order (level 0, level 1 regular then shifted, level 2
// regular then shifted).
//
// Cost: building a PyramidAccumulator is O(B + (W + H) * ceil(B / 64)) for B
// blocks (a bit mask of blocks per image column and per image row, so that
// a point's blocks are the AND of two masks); accumulating is
// O(n * (ceil(B / 64) + blocks per point)), about 20 ns per patch at level 2,
// with no allocation. normalize_pyramid is O(K * B). Memory: the two masks,
// (W + H) * 8 bytes per 64 blocks.
//
// Level weights (Lazebnik, Schmid & Ponce 2006, "spatial pyramid matching"):
// with L the top level, LevelWeighting::spm gives level 0 the weight 1/2^L
// and level l >= 1 the weight 1/2^(L-l+1) (1/4, 1/4, 1/2 for L = 2), which
// makes the HIK of two pyramids the pyramid match kernel; power2 gives
// 1/2^(L-l) (1/4, 1/2, 1), libhik 2^l (1, 2, 4: the authors' code, libHIK's
// CodeBook::TranslateOneImage with ratio = 2, on raw counts), uniform gives 1
// everywhere.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

namespace centrist::codebook {

/// What is L1-normalised after counting (before the level weights apply).
enum class BowNormalization {
  none,    ///< raw counts (times the level weight)
  block,   ///< each block's K-histogram sums to 1 (an empty block stays 0)
  level,   ///< the blocks of each level together sum to 1 (Lazebnik's "normalise by the number of features")
  global,  ///< the whole weighted vector sums to 1
};
std::string to_string(BowNormalization normalization);
/// @throws std::invalid_argument naming the accepted values.
BowNormalization bow_normalization_from_string(std::string_view name);

enum class LevelWeighting {
  uniform,  ///< every level weighs 1
  spm,      ///< Lazebnik et al. 2006: 1/2^L for level 0, 1/2^(L-l+1) for level l >= 1
  power2,   ///< 1/2^(L-l): the finest level weighs 1, each coarser one half as much
  libhik,   ///< 2^l: level 0 weighs 1, each finer one twice as much (libHIK's ratio = 2)
};
std::string to_string(LevelWeighting weighting);
/// @throws std::invalid_argument naming the accepted values.
LevelWeighting level_weighting_from_string(std::string_view name);

struct BowParams {
  int levels = 2;  ///< Wu & Rehg VI / SPEC 2: level 2 pyramid, 31 blocks
  /// Our choice: per-level L1 with the spm weights is the normalisation of
  /// the spatial pyramid matching papers that Wu & Rehg follow (Lazebnik et
  /// al. normalise every level by the number of features); it makes vectors
  /// of images of different sizes comparable under HIK while keeping the
  /// within-level spatial distribution, which per-block L1 discards. (The
  /// authors' code counts raw codewords weighted by LevelWeighting::libhik:
  /// the paper protocol, classifiers/pipeline/protocol.cpp.)
  /// Comparison of the normalisations: benchmarks/README.md.
  BowNormalization normalization = BowNormalization::level;
  LevelWeighting weighting = LevelWeighting::spm;  ///< Lazebnik et al. 2006 (see the file comment)
  /// @throws std::invalid_argument unless 0 <= levels <= 4.
  void validate() const;
  bool operator==(const BowParams&) const = default;
};

/// Weight of `level` in a pyramid of levels 0..top_level.
double level_weight(LevelWeighting weighting, int level, int top_level);

/// Length of an encoded vector: words * pyramid_block_count(levels).
std::size_t bow_dimension(int words, int levels);

/// Maps patch centres to pyramid blocks for one image size and adds codeword
/// counts. Immutable after construction: one accumulator can serve many
/// threads.
class PyramidAccumulator {
 public:
  /// @throws std::invalid_argument as core::pyramid_blocks does (level
  ///         outside [0, 6], image smaller than 2^(levels+1) pixels).
  PyramidAccumulator(int levels, int width, int height);

  int levels() const noexcept { return levels_; }
  int block_count() const noexcept { return block_count_; }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }

  /// Blocks containing `p` (ascending): the blocks of core::pyramid_blocks
  /// whose rectangle contains it; empty outside the image.
  std::vector<int> blocks_containing(cv::Point p) const;

  /// For every i with words[i] >= 0: counts[b * K + words[i]] += 1 for every
  /// block b containing centres[i]. Words equal to -1 (excluded patches) and
  /// centres outside the image are skipped.
  /// @param counts block_count() * K values, added to (not cleared).
  /// @throws std::invalid_argument for a word outside [-1, K).
  void accumulate(const int* words, const cv::Point* centres, std::size_t n, int K, float* counts) const;

 private:
  int levels_;
  int width_;
  int height_;
  int block_count_;
  int mask_words_;                    ///< uint64 words per mask: ceil(block_count / 64)
  std::vector<std::uint64_t> x_masks_;  ///< width x mask_words_: blocks whose x-range holds x
  std::vector<std::uint64_t> y_masks_;  ///< height x mask_words_
};

/// Applies `params` (normalisation, then level weights) in place to the
/// block-major counts of `words` codewords.
/// @throws std::invalid_argument when params are invalid.
void normalize_pyramid(float* counts, int words, const BowParams& params);

/// Counts + normalisation in one call: the encoded vector of one image.
/// @param words per patch, -1 for patches left out.
std::vector<float> bow_pyramid(const std::vector<int>& words, const std::vector<cv::Point>& centres, int K,
                               int width, int height, const BowParams& params = {});

}  // namespace centrist::codebook
