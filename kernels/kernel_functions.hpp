// Kernel functions on dense float rows: histogram intersection (HIK), linear,
// RBF and additive chi-square, for one pair and for one query against a batch
// of rows (OpenCV's SVM::Kernel::calc(vcount, n, vecs, another, results)
// shape).
//
//   k_hik(x, y)    = sum_i min(x_i, y_i)                       (Swain & Ballard 1991)
//   k_linear(x, y) = sum_i x_i y_i
//   k_rbf(x, y)    = exp(-gamma * sum_i (x_i - y_i)^2)
//   k_chi2(x, y)   = sum_i 2 x_i y_i / (x_i + y_i), a term is 0 when x_i + y_i = 0
//                    (the additive chi-square kernel of VLFeat's homkermap; it
//                    is positive definite on non-negative data)
//
// HIK, linear and chi2 are additive: k(x, y) = sum_i k_i(x_i, y_i), and
// k_i(0, y) = 0 for non-negative y (linear and chi2: for every y), which is
// what the sparse code of sparse_kernels.hpp exploits.
//
//   KernelParams rbf{KernelKind::rbf, 0x1p-7};
//   float k = kernel_value(rbf, x, y, d);
//   std::vector<float> row(X.rows());
//   kernel_row(rbf, q, X, row.data());          // k(q, X.row(j)) for every j
//
// Cost: one pair O(d) (vectorised: the loops keep 16 independent float
// partial sums, so they compile to SSE/AVX2/AVX-512 without -ffast-math and
// give the same bits on every instruction set; the SSE4.2, AVX2 or AVX-512
// version is chosen at run time, core/isa.hpp). A batch of n rows: O(n d), parallel
// over rows with TBB when n d is large. Memory: none beyond the output.
// Data layout: one sample per row, row-major (matrix.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "kernels/matrix.hpp"

namespace centrist::kernels {

enum class KernelKind { linear, hik, rbf, chi2 };

/// "linear", "hik", "rbf", "chi2".
std::string to_string(KernelKind kind);
/// @throws std::invalid_argument for another name.
KernelKind kernel_kind_from_string(std::string_view name);

/// True for the additive kernels (linear, hik, chi2).
constexpr bool is_additive(KernelKind kind) noexcept { return kind != KernelKind::rbf; }

struct KernelParams {
  KernelKind kind = KernelKind::hik;  ///< SPEC 4: the bag-of-words classifier uses HIK
  /// RBF width (other kernels ignore it). Wu & Rehg recommend 2^-7 for
  /// spatial PACT on features scaled to [-1, 1] (SPEC 3).
  double gamma = 0x1p-7;

  /// @throws std::invalid_argument when gamma is not finite and > 0 (RBF).
  void validate() const;
  bool operator==(const KernelParams&) const = default;
};

/// sum_i min(a_i, b_i).
float hik(const float* a, const float* b, std::size_t n) noexcept;
/// sum_i a_i b_i.
float dot(const float* a, const float* b, std::size_t n) noexcept;
/// sum_i (a_i - b_i)^2.
float squared_distance(const float* a, const float* b, std::size_t n) noexcept;
/// sum_i |a_i - b_i|.
float l1_distance(const float* a, const float* b, std::size_t n) noexcept;
/// exp(-gamma * squared_distance(a, b, n)).
float rbf(const float* a, const float* b, std::size_t n, double gamma) noexcept;
/// sum_i 2 a_i b_i / (a_i + b_i), terms with a_i + b_i <= 0 count 0 (meant
/// for non-negative data).
float chi2(const float* a, const float* b, std::size_t n) noexcept;

/// The kernel of `params` on one pair.
float kernel_value(const KernelParams& params, const float* a, const float* b, std::size_t n) noexcept;

/// Four pairs at once, (a, b[0]) .. (a, b[3]): the same bits as four
/// kernel_value() calls, with a's values loaded once (what the blocked
/// kernel matrices use).
void kernel_values_x4(const KernelParams& params, const float* a, const float* const* b, std::size_t n,
                      float* out) noexcept;

/// HIK of 8-bit counts (integer histograms, e.g. bag-of-words counts or
/// libHIK's patch histograms scaled to 128), four pairs (a, b[r]) at once:
/// out[r] = sum_i min(a_i, b[r]_i), exact. 32 lanes of 16-bit sums (blocks
/// of at most 8192 entries), so about four times the float loop's speed.
void hik_u8_x4(const std::uint8_t* a, const std::uint8_t* const* b, std::size_t n, std::uint32_t* out) noexcept;
/// One pair of 8-bit count vectors.
std::uint32_t hik_u8(const std::uint8_t* a, const std::uint8_t* b, std::size_t n) noexcept;

/// sum_i min(a_i, b_i) of 16-bit integer vectors, exact while the sum stays below 2^32.
std::uint32_t hik_u16(const std::uint16_t* a, const std::uint16_t* b, std::size_t n) noexcept;
/// sum_i a_i b_i of 16-bit integer vectors, exact while the sum stays below 2^32.
std::uint32_t dot_u16(const std::uint16_t* a, const std::uint16_t* b, std::size_t n) noexcept;

/// out[j] = k(q, X.row(j)) for begin <= j < end only, serially (out is
/// indexed by j). Same bits as kernel_value().
void kernel_row_range(const KernelParams& params, const float* q, const RowsRef& X, std::size_t begin, std::size_t end,
                      float* out) noexcept;

/// out[j] = k(q, X.row(j)) for j < X.rows(); q has X.cols() floats.
/// Parallel over rows (TBB) when X is large; each entry is computed exactly
/// as kernel_value() computes it, so results do not depend on threads.
/// @throws std::invalid_argument for an invalid `params`.
void kernel_row(const KernelParams& params, const float* q, const RowsRef& X, float* out);

}  // namespace centrist::kernels
