// Codeword maps (Wu & Rehg section VI, Fig. 16; SPEC 4, last point): every
// pixel (x, y) gets the index of the codeword nearest to the CENTRIST of the
// window [x-8, x+8) x [y-8, y+8) around it (for the codebook's patch size p,
// [x - p/2, x - p/2 + p)), exactly as Codebook::assign_histograms would
// assign that window's histogram.
//
//   const CodewordMapper mapper(codebook);          // once per codebook
//   cv::Mat1i words = mapper.map(gray);             // kMapOutside where the window leaves the CT image
//   cv::Mat3b picture = render_codeword_map(words); // codeword_map_render.hpp
//
// How it stays fast: both codebook kernels are additive over bins, d(x, j) =
// A_j + sum_b g_j(b, x_b) (Euclidean: (x_b - c_jb)^2; HIK: x_b - (2/n_j)
// T_jb[x_b], SPEC 4a), and the patch preprocessing is per bin for a fixed
// patch area (patch_set.hpp). The mapper tabulates g_j(b, v) once for every
// bin b and every preprocessed value v a window can produce (from the
// codebook's own Codebook::distances, so it never re-implements a kernel), in
// fixed point (units of 2^-s, s chosen from an exact bound on any window's
// distance so that int32 never overflows), and stores the steps between
// consecutive values. Along a row the window slides one column at a time (p
// CT values out, p in); each unit change of a count moves its bin's value by
// at most one step, i.e. adds or subtracts one row of K integers to the K
// running distances (exact: integer sums telescope, no drift). The codeword
// is the arg-min; when the runner-up is within the fixed-point error bound
// ((z + 2) 2^-s for z non-zero bins) of the minimum, the window is
// re-assigned with the codebook's exact Codebook::nearest (a few windows per
// image), so the map equals brute-force assignment pixel for pixel.
//
// Cost: building the mapper is 2 x 256 x V calls of Codebook::distances (V
// distinct preprocessed values, 129 for l1 / sqrt at scale 128) and a
// 256 x 256^2 knapsack for the bound; its table takes 256 V K' 4 bytes
// (K' = K rounded up to 16: 27 MB for K = 200, V = 129). A map costs per
// row O(p^2 + sum of values x K) to start and per pixel O(2p + u K), u ~ 5-15
// value steps per slide, against O(p^2 + z K) per pixel for brute force;
// measured in benchmarks/README.md ("Bag-of-words encoding"). Rows run in
// parallel (TBB); the result does not depend on the number of threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "codebook/codebook.hpp"
#include "core/aligned_vector.hpp"

namespace centrist::codebook {

/// Map value of a pixel whose window leaves the census-transform image.
inline constexpr int kMapOutside = -1;
/// Map value of a window the codebook leaves out (pixel variance below
/// patch_params().min_variance, as Codebook::assign does for patches).
inline constexpr int kMapExcluded = -2;

struct CodewordMapStats {
  std::size_t windows = 0;    ///< pixels with a full window
  std::size_t excluded = 0;   ///< of which left out (low variance)
  std::size_t fallbacks = 0;  ///< windows re-assigned exactly (near ties)
};

class CodewordMapper {
 public:
  /// @throws std::invalid_argument on an empty codebook, or one whose
  ///         distances are not additive over bins (checked on a sample).
  explicit CodewordMapper(const Codebook& codebook);

  /// Codeword index of every pixel of `gray` (kMapOutside / kMapExcluded
  /// where there is none), same size as `gray`.
  /// @param stats when not null, receives counts for this map.
  cv::Mat1i map(const cv::Mat1b& gray, CodewordMapStats* stats = nullptr) const;

  const Codebook& codebook() const noexcept { return codebook_; }
  int window() const noexcept { return window_; }
  /// Bytes held by the distance table.
  std::size_t table_bytes() const noexcept { return table_.size() * sizeof(std::int32_t); }
  /// Fixed-point scale exponent s (table entries are g * 2^s).
  int scale_bits() const noexcept { return scale_bits_; }

 private:
  void map_row(const cv::Mat1b& gray, const cv::Mat1b& ct, const cv::Mat1i& sums, const cv::Mat1d& squares, int y,
               cv::Mat1i& out, CodewordMapStats& stats) const;

  Codebook codebook_;
  int window_ = 16;                      ///< patch side p
  int k_ = 0;
  int kpad_ = 0;                         ///< K rounded up to 16
  int values_ = 0;                       ///< V, distinct preprocessed values (incl. 0)
  std::vector<int> value_index_;         ///< raw count h in [0, p^2] -> value index
  std::vector<std::uint8_t> value_step_;  ///< raw count h -> 1 when value(h) != value(h - 1)
  std::vector<std::int32_t> base_;       ///< A_j * 2^s, kpad_ entries (padding: INT32_MAX / 2)
  /// (bin * V + vi) * kpad_ + j: (g_j(bin, value vi) - g_j(bin, value vi-1)) * 2^s,
  /// as uint32 (modular arithmetic); row vi = 0 unused. Rows of kpad_ words start on cache lines.
  core::AlignedVector<std::uint32_t> table_;
  int scale_bits_ = 0;
};

/// The codeword of the window around `p` computed the plain way: its
/// histogram by a loop over p^2 CT pixels, its variance over the image
/// pixels, then Codebook::assign_histograms. kMapOutside / kMapExcluded as
/// for CodewordMapper::map. The reference for tests and benchmarks.
int codeword_at(const Codebook& codebook, const cv::Mat1b& gray, const cv::Mat1b& ct, cv::Point p);

/// The whole map the plain way (codeword_at for every pixel, rows in
/// parallel): O(W H (p^2 + z K)).
cv::Mat1i codeword_map_naive(const Codebook& codebook, const cv::Mat1b& gray);

}  // namespace centrist::codebook
