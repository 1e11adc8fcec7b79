// Explicit feature maps of the histogram intersection kernel
// k(x, y) = sum_d min(x_d, y_d): a map psi of each value such that
// k(x, y) ~ <psi(x), psi(y)>, so that a linear SVM on the mapped vectors
// approximates the HIK SVM with training and prediction linear in n.
// Both maps send 0 to 0, so they keep the sparsity of bag-of-words pyramids.
//
// - homogeneous: Vedaldi & Zisserman's homogeneous kernel map ("Efficient
//   additive kernels via explicit feature maps", PAMI 2012; VLFeat's
//   vl_homogeneouskernelmap): with the signature K(l) = exp(-|l| / 2) of the
//   intersection kernel (min(x, y) = sqrt(xy) K(log(y / x))) and its
//   spectrum kappa(w) = (2 / pi) / (1 + 4 w^2), the map of x > 0 is the
//   2n + 1 values
//     x^(g/2) sqrt(L kappa_0),
//     x^(g/2) sqrt(2 L kappa_j) cos(j L log x), x^(g/2) sqrt(2 L kappa_j) sin(j L log x)   (j = 1..n)
//   with L = 2 pi / period and g the homogeneity degree (1: the intersection
//   kernel itself). Uniform window: kappa_j = kappa(jL) (VLFeat's uniform
//   window). Rectangular window: the Fourier coefficients of K truncated to
//   one period, in closed form kappa(jL) (1 - (-1)^j exp(-period / 4))
//   (VLFeat integrates the same numerically and so differs slightly).
//   <psi(x), psi(y)> = sqrt(xy)^g Khat(log(y / x)) with Khat the n-term
//   Fourier series of the periodic signature (error bound below). The map
//   is scale-free: for x = m 2^e (1 <= m < 2), psi(x) is a table of psi(m)
//   over the mantissa (kMantissaSteps steps, linear interpolation) scaled
//   by 2^(e g / 2) and rotated by the angle j L e log 2: every normal float
//   is mapped (VLFeat's table stops at 2^-20 and 2^8).
// - piecewise: Maji & Berg's piecewise-linear encoding ("Max-margin
//   additive classifiers for detection", ICCV 2009; Maji, Berg & Malik,
//   PAMI 2013, the dense encoding phi_1): each dimension's range [0, top_d]
//   (top_d: its largest training value) is cut into `bins` equal bins of
//   width D_d, and x becomes sqrt(D_d) times the vector
//   (1, ..., 1, frac, 0, ..., 0) with floor(x / D_d) ones. Then
//   <psi(x), psi(y)> = min(x, y) exactly unless x and y fall in the same
//   bin, where it is at most D_d / 4 smaller; values above top_d map to all
//   ones (still exact against training values). ceil(x / D_d) <= bins
//   outputs per value.
// Negative values map to -psi(|x|) (VLFeat's extension to the real line);
// non-finite and subnormal values map to 0.
//
//   HikFeatureMap map(HikMapParams{}, kernels::SparseRows::from_dense(X));
//   std::vector<float> v(map.width());
//   std::size_t n = map.map_value(d, x, v.data());   // outputs map.offset(d) .. + n
//   MappedRow row;
//   map.map_row(S.row_indices(i), S.row_values(i), S.row_nnz(i), row);
//   double f = row.dot(w);                             // w: map.output_dimension() weights
//
// Layout: dimension d of the input owns the outputs [d * width(), (d + 1) *
// width()) and a value's outputs are the first map_value() of them.
// Error bound (homogeneous; signature_error_bound() below): with
// l = log(y / x), |<psi(x), psi(y)> - (xy)^(g/2) K(l)| <= (xy)^(g/2) (T_n +
// |P(l) - K(l)|) plus the table's interpolation error (about 1e-6 of
// (xy)^(g/2) for kMantissaSteps = 128), where T_n = sum_{j > n} 2 L kappa_j
// is the tail of the Fourier series and P is the periodic function the
// series converges to: K truncated to [-period / 2, period / 2] and repeated
// (rectangular window: P = K within one period) or the sum of K over all
// shifts by the period (uniform window). For g = 1, (xy)^(1/2) K(l) = min(x, y).
// Cost: map_value O(width()); map_row O(nnz width()); the tables are a few
// KB (homogeneous) or 12 bytes per input dimension (piecewise).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "kernels/sparse_rows.hpp"

namespace centrist::classifiers {

enum class HikMapKind {
  homogeneous,  ///< Vedaldi & Zisserman, 2n + 1 outputs per value
  piecewise,    ///< Maji & Berg, up to `bins` outputs per value
};
/// "homogeneous", "piecewise".
std::string to_string(HikMapKind kind);
/// @throws std::invalid_argument for another name.
HikMapKind hik_map_kind_from_string(std::string_view name);

enum class HikMapWindow {
  uniform,      ///< kappa sampled at jL (VLFeat's uniform window)
  rectangular,  ///< the signature truncated to one period (VLFeat's recommendation)
};
/// "uniform", "rectangular".
std::string to_string(HikMapWindow window);
/// @throws std::invalid_argument for another name.
HikMapWindow hik_map_window_from_string(std::string_view name);

// Defaults: homogeneous, order 1, uniform window, chosen by 5-fold
// cross-validation on the training images of two 15-scene splits against
// order 2, the rectangular window and the piecewise map with 8 to 32 bins
// (docs/hik-linear.md): the best mean accuracy with the fewest outputs.
struct HikMapParams {
  HikMapKind kind = HikMapKind::homogeneous;
  /// Homogeneous: the order n (2n + 1 outputs per value). Vedaldi &
  /// Zisserman find n = 1..3 enough for the intersection kernel.
  int order = 1;
  /// Homogeneous: the period of the signature in log(y / x); 0 means
  /// VLFeat's default for the window and order (rectangular: 2 log(n + 0.99)
  /// + 3.52, uniform: 2.38 log(n + 0.8) + 5.6).
  double period = 0.0;
  /// Homogeneous: the homogeneity degree g (1: the intersection kernel).
  double gamma = 1.0;
  /// Homogeneous: the window (VLFeat recommends rectangular; uniform
  /// cross-validated better here).
  HikMapWindow window = HikMapWindow::uniform;
  /// Piecewise: bins per dimension (Maji & Berg use a few tens; our choice).
  int bins = 16;

  /// @throws std::invalid_argument for order outside [1, 16], a period that
  ///         is not finite and >= 0, gamma outside (0, 2], bins outside [1, 1024].
  void validate() const;
  /// The period used (the default when period == 0).
  double resolved_period() const;
  /// Outputs per input dimension: 2n + 1 or bins.
  std::size_t width() const;
  bool operator==(const HikMapParams&) const = default;
};

/// The mapped form of one sparse row: every output's index (ascending) and value.
struct MappedRow {
  std::vector<std::uint32_t> index;
  std::vector<float> values;

  /// sum over outputs of w[index] * value, in order (double accumulation).
  double dot(const double* w) const noexcept;
  /// w[index] += delta * value for every output.
  void add(double delta, double* w) const noexcept;
  /// sum of the squared output values.
  double squared_norm() const noexcept;
};

class HikFeatureMap {
 public:
  /// Mantissa steps of the homogeneous map's table (our choice: its
  /// interpolation error is far below the Fourier truncation error).
  static constexpr int kMantissaSteps = 256;

  HikFeatureMap() = default;
  /// The map for `dimension` input values (homogeneous only: nothing to fit).
  /// @throws std::invalid_argument for invalid params or the piecewise kind.
  HikFeatureMap(const HikMapParams& params, std::size_t dimension);
  /// The map fitted to training rows (piecewise: the largest value of each
  /// dimension; negative values count by their magnitude).
  /// @throws std::invalid_argument for invalid params.
  HikFeatureMap(const HikMapParams& params, const kernels::SparseRows& X);
  /// A piecewise map with the given tops (the archived state).
  /// @throws std::invalid_argument for invalid params, another kind, or a
  ///         top that is not finite and >= 0.
  static HikFeatureMap piecewise(const HikMapParams& params, std::vector<float> tops);

  const HikMapParams& params() const noexcept { return params_; }
  std::size_t input_dimension() const noexcept { return dimension_; }
  std::size_t width() const noexcept { return width_; }
  std::size_t output_dimension() const noexcept { return dimension_ * width_; }
  /// Piecewise: the top of each dimension's grid (empty for homogeneous).
  const std::vector<float>& tops() const noexcept { return tops_; }

  /// First output of input dimension `d`.
  std::size_t offset(std::uint32_t d) const noexcept { return static_cast<std::size_t>(d) * width_; }
  /// Writes the outputs of value x in dimension d < input_dimension() to
  /// out[0..n) and returns n <= width() (0 for x == 0).
  std::size_t map_value(std::uint32_t d, float x, float* out) const noexcept;
  /// Maps the non-zeros (indices ascending, < input_dimension()) of one row.
  void map_row(const std::uint32_t* indices, const float* values, std::size_t nnz, MappedRow& out) const;
  /// <psi(x), psi(y)> of two dense vectors of input_dimension() values, in
  /// double: the kernel the linear SVM on the map works with.
  double kernel(const float* x, const float* y) const;

  /// Homogeneous: the tail T_n of the Fourier series (see the file comment).
  /// 0 for piecewise.
  double fourier_tail() const;
  /// Homogeneous: the bound T_n + |P(l) - K(l)| on |Khat(l) - K(l)| at the
  /// log-ratio l (see the file comment). 0 for piecewise.
  double signature_error_bound(double log_ratio) const;

  bool operator==(const HikFeatureMap& other) const {
    return params_ == other.params_ && dimension_ == other.dimension_ && tops_ == other.tops_;
  }

 private:
  void build_homogeneous_tables();
  double compute_fourier_tail() const;
  std::size_t map_homogeneous(float x, float* out) const noexcept;
  std::size_t map_piecewise(std::uint32_t d, float x, float* out) const noexcept;

  HikMapParams params_;
  std::size_t dimension_ = 0;
  std::size_t width_ = 1;
  // Homogeneous: psi(m) at m = 1 + k / kMantissaSteps (k = 0..steps, width_
  // each), and per biased float exponent the factors 2^(e g / 2) times
  // (1, cos, sin) of the rotation angles (1 + 2n each).
  std::vector<float> mantissa_table_;
  std::vector<float> exponent_table_;
  double tail_ = 0.0;
  // Piecewise: per dimension top_d, bins / top_d, sqrt(top_d / bins).
  std::vector<float> tops_;
  std::vector<float> inverse_width_;
  std::vector<float> scale_;
};

}  // namespace centrist::classifiers
