#include "classifiers/hik_feature_map.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "core/enum_names.hpp"

namespace centrist::classifiers {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kMantissaShift = 23 - 8;  // 2^8 = kMantissaSteps table steps in the 23 mantissa bits
static_assert((1 << (23 - kMantissaShift)) == HikFeatureMap::kMantissaSteps);

// Spectrum of the intersection kernel's signature exp(-|l| / 2).
double spectrum(double omega) { return (2.0 / kPi) / (1.0 + 4.0 * omega * omega); }

// kappa_j of the window (file comment of the header).
double window_kappa(const HikMapParams& p, int j) {
  const double period = p.resolved_period();
  const double L = 2.0 * kPi / period;
  const double k = spectrum(j * L);
  if (p.window == HikMapWindow::uniform) return k;
  return k * (1.0 - (j % 2 == 0 ? 1.0 : -1.0) * std::exp(-period / 4.0));
}

}  // namespace

CENTRIST_ENUM_NAMES(HikMapKind, hik_map_kind_from_string, "HIK feature map",
                    {HikMapKind::homogeneous, "homogeneous"}, {HikMapKind::piecewise, "piecewise"})

CENTRIST_ENUM_NAMES(HikMapWindow, hik_map_window_from_string, "HIK map window",
                    {HikMapWindow::uniform, "uniform"}, {HikMapWindow::rectangular, "rectangular"})

void HikMapParams::validate() const {
  if (order < 1 || order > 16) throw std::invalid_argument("HikMapParams: order must be in [1, 16], got " + std::to_string(order));
  if (!(std::isfinite(period) && period >= 0.0)) throw std::invalid_argument("HikMapParams: period must be finite and >= 0");
  if (!(gamma > 0.0 && gamma <= 2.0)) throw std::invalid_argument("HikMapParams: gamma must be in (0, 2], got " + std::to_string(gamma));
  if (bins < 1 || bins > 1024) throw std::invalid_argument("HikMapParams: bins must be in [1, 1024], got " + std::to_string(bins));
}

double HikMapParams::resolved_period() const {
  if (period > 0.0) return period;
  // VLFeat's vl_homogeneouskernelmap_new defaults for the intersection kernel.
  const double p = window == HikMapWindow::rectangular ? 2.00 * std::log(order + 0.99) + 3.52
                                                       : 2.38 * std::log(order + 0.8) + 5.6;
  return std::max(p, 1.0);
}

std::size_t HikMapParams::width() const {
  return kind == HikMapKind::homogeneous ? static_cast<std::size_t>(2 * order + 1) : static_cast<std::size_t>(bins);
}

double MappedRow::dot(const double* w) const noexcept {
  double s = 0.0;
  for (std::size_t k = 0; k < index.size(); ++k) s += w[index[k]] * static_cast<double>(values[k]);
  return s;
}

void MappedRow::add(double delta, double* w) const noexcept {
  for (std::size_t k = 0; k < index.size(); ++k) w[index[k]] += delta * static_cast<double>(values[k]);
}

double MappedRow::squared_norm() const noexcept {
  double s = 0.0;
  for (float v : values) s += static_cast<double>(v) * v;
  return s;
}

HikFeatureMap::HikFeatureMap(const HikMapParams& params, std::size_t dimension)
    : params_(params), dimension_(dimension), width_(params.width()) {
  params_.validate();
  if (params_.kind != HikMapKind::homogeneous) {
    throw std::invalid_argument("HikFeatureMap: the piecewise map must be fitted to training rows");
  }
  build_homogeneous_tables();
}

HikFeatureMap::HikFeatureMap(const HikMapParams& params, const kernels::SparseRows& X)
    : params_(params), dimension_(X.cols()), width_(params.width()) {
  params_.validate();
  if (params_.kind == HikMapKind::homogeneous) {
    build_homogeneous_tables();
    return;
  }
  std::vector<float> tops(X.cols(), 0.0f);
  for (std::size_t e = 0; e < X.nnz(); ++e) {
    float& t = tops[X.indices()[e]];
    t = std::max(t, std::abs(X.values()[e]));
  }
  *this = piecewise(params, std::move(tops));
}

HikFeatureMap HikFeatureMap::piecewise(const HikMapParams& params, std::vector<float> tops) {
  params.validate();
  if (params.kind != HikMapKind::piecewise) throw std::invalid_argument("HikFeatureMap::piecewise: the parameters are not piecewise");
  HikFeatureMap m;
  m.params_ = params;
  m.dimension_ = tops.size();
  m.width_ = params.width();
  m.inverse_width_.assign(tops.size(), 0.0f);
  m.scale_.assign(tops.size(), 0.0f);
  const auto bins = static_cast<float>(params.bins);
  for (std::size_t d = 0; d < tops.size(); ++d) {
    const float t = tops[d];
    if (!(std::isfinite(t) && t >= 0.0f)) throw std::invalid_argument("HikFeatureMap::piecewise: a top is not finite and >= 0");
    if (t > 0.0f) {
      m.inverse_width_[d] = bins / t;
      m.scale_[d] = std::sqrt(t / bins);
    }
  }
  m.tops_ = std::move(tops);
  return m;
}

void HikFeatureMap::build_homogeneous_tables() {
  const int n = params_.order;
  const double g = params_.gamma;
  const double L = 2.0 * kPi / params_.resolved_period();
  std::vector<double> amplitude(static_cast<std::size_t>(n + 1));
  amplitude[0] = std::sqrt(L * window_kappa(params_, 0));
  for (int j = 1; j <= n; ++j) amplitude[static_cast<std::size_t>(j)] = std::sqrt(2.0 * L * window_kappa(params_, j));

  mantissa_table_.assign(static_cast<std::size_t>(kMantissaSteps + 1) * width_, 0.0f);
  for (int k = 0; k <= kMantissaSteps; ++k) {
    const double m = 1.0 + static_cast<double>(k) / kMantissaSteps;
    const double mg = std::pow(m, g / 2.0);
    const double lm = std::log(m);
    float* row = mantissa_table_.data() + static_cast<std::size_t>(k) * width_;
    row[0] = static_cast<float>(amplitude[0] * mg);
    for (int j = 1; j <= n; ++j) {
      const double a = amplitude[static_cast<std::size_t>(j)] * mg;
      row[2 * j - 1] = static_cast<float>(a * std::cos(j * L * lm));
      row[2 * j] = static_cast<float>(a * std::sin(j * L * lm));
    }
  }
  // Biased exponents 0 (zero, subnormals) and 255 (inf, NaN) keep zero
  // factors: those values map to 0.
  exponent_table_.assign(256 * width_, 0.0f);
  for (int biased = 1; biased < 255; ++biased) {
    const int e = biased - 127;
    const double scale = std::exp2(e * g / 2.0);
    float* row = exponent_table_.data() + static_cast<std::size_t>(biased) * width_;
    row[0] = static_cast<float>(scale);
    for (int j = 1; j <= n; ++j) {
      const double angle = j * L * e * std::numbers::ln2;
      row[2 * j - 1] = static_cast<float>(scale * std::cos(angle));
      row[2 * j] = static_cast<float>(scale * std::sin(angle));
    }
  }
  tail_ = compute_fourier_tail();
}

std::size_t HikFeatureMap::map_homogeneous(float x, float* out) const noexcept {
  const auto bits = std::bit_cast<std::uint32_t>(x);
  const std::uint32_t biased = (bits >> 23) & 0xFFu;
  if (biased == 0 || biased == 255) return 0;
  const std::uint32_t mantissa = bits & 0x7FFFFFu;
  const std::uint32_t k = mantissa >> kMantissaShift;
  const float t = static_cast<float>(mantissa & ((1u << kMantissaShift) - 1u)) * (1.0f / (1u << kMantissaShift));
  const float* a = mantissa_table_.data() + k * width_;
  const float* b = a + width_;
  const float* f = exponent_table_.data() + biased * width_;
  const float sign = (bits >> 31) != 0 ? -1.0f : 1.0f;
  out[0] = sign * f[0] * (a[0] + t * (b[0] - a[0]));
  for (std::size_t j = 1; j < width_; j += 2) {
    const float c = a[j] + t * (b[j] - a[j]);
    const float s = a[j + 1] + t * (b[j + 1] - a[j + 1]);
    // The angle of x = m 2^e is that of m plus j L e log 2 (f: its cos, sin, times 2^(e g / 2)).
    out[j] = sign * (f[j] * c - f[j + 1] * s);
    out[j + 1] = sign * (f[j + 1] * c + f[j] * s);
  }
  return width_;
}

std::size_t HikFeatureMap::map_piecewise(std::uint32_t d, float x, float* out) const noexcept {
  const float ax = std::abs(x);
  if (!(ax > 0.0f && ax <= std::numeric_limits<float>::max()) || inverse_width_[d] == 0.0f) return 0;
  const float scale = x < 0.0f ? -scale_[d] : scale_[d];
  const float t = ax * inverse_width_[d];
  if (!(t < static_cast<float>(params_.bins))) {
    std::fill(out, out + width_, scale);
    return width_;
  }
  const auto full = static_cast<std::size_t>(t);
  std::fill(out, out + full, scale);
  const float frac = t - static_cast<float>(full);
  if (frac == 0.0f) return full;
  out[full] = scale * frac;
  return full + 1;
}

std::size_t HikFeatureMap::map_value(std::uint32_t d, float x, float* out) const noexcept {
  return params_.kind == HikMapKind::homogeneous ? map_homogeneous(x, out) : map_piecewise(d, x, out);
}

void HikFeatureMap::map_row(const std::uint32_t* indices, const float* values, std::size_t nnz, MappedRow& out) const {
  out.index.resize(nnz * width_);
  out.values.resize(nnz * width_);
  std::size_t used = 0;
  for (std::size_t e = 0; e < nnz; ++e) {
    const std::size_t n = map_value(indices[e], values[e], out.values.data() + used);
    const auto first = static_cast<std::uint32_t>(offset(indices[e]));
    for (std::size_t j = 0; j < n; ++j) out.index[used + j] = first + static_cast<std::uint32_t>(j);
    used += n;
  }
  out.index.resize(used);
  out.values.resize(used);
}

double HikFeatureMap::kernel(const float* x, const float* y) const {
  std::vector<float> px(width_), py(width_);
  double s = 0.0;
  for (std::size_t d = 0; d < dimension_; ++d) {
    const auto dd = static_cast<std::uint32_t>(d);
    const std::size_t nx = map_value(dd, x[d], px.data());
    const std::size_t ny = map_value(dd, y[d], py.data());
    for (std::size_t j = 0; j < std::min(nx, ny); ++j) s += static_cast<double>(px[j]) * py[j];
  }
  return s;
}

double HikFeatureMap::fourier_tail() const { return tail_; }

double HikFeatureMap::compute_fourier_tail() const {
  const double period = params_.resolved_period();
  const double L = 2.0 * kPi / period;
  // Terms up to J summed, the rest bounded by the integral of
  // 2 L (2 / pi) (1 + exp(-period / 4)) / (4 L^2 j^2) from J on.
  constexpr int J = 1 << 16;
  double tail = 0.0;
  for (int j = J; j > params_.order; --j) tail += 2.0 * L * window_kappa(params_, j);
  return tail + (1.0 + std::exp(-period / 4.0)) / (kPi * L * J);
}

double HikFeatureMap::signature_error_bound(double log_ratio) const {
  if (params_.kind != HikMapKind::homogeneous) return 0.0;
  const double period = params_.resolved_period();
  const double K = std::exp(-std::abs(log_ratio) / 2.0);
  // u: the log-ratio reduced to [0, period); P: the function the series converges to.
  const double u = log_ratio - period * std::floor(log_ratio / period);
  double P = 0.0;
  if (params_.window == HikMapWindow::rectangular) {
    P = std::exp(-std::min(u, period - u) / 2.0);
  } else {
    const double q = std::exp(-period / 2.0);
    P = (std::exp(-u / 2.0) + q * std::exp(u / 2.0)) / (1.0 - q);
  }
  return fourier_tail() + std::abs(P - K);
}

}  // namespace centrist::classifiers
