#include "kernels/kernel_functions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/simd.hpp"

namespace centrist::kernels {
namespace {

// Sixteen independent partial sums: GCC vectorises the lane loop at every
// ISA level (no reassociation needed), and the final reduction order is fixed
// in the source, so every instruction-set clone returns the same bits.
constexpr std::size_t kLanes = 16;

template <typename Term>
[[gnu::always_inline]] inline float lane_sum(const float* a, const float* b, std::size_t n, Term term) noexcept {
  float acc[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    for (std::size_t k = 0; k < kLanes; ++k) acc[k] += term(a[i + k], b[i + k]);
  }
  float tail = 0.0f;
  for (; i < n; ++i) tail += term(a[i], b[i]);
  float s = 0.0f;
  for (std::size_t k = 0; k < kLanes; ++k) s += acc[k];
  return s + tail;
}

// lane_sum for four b vectors sharing a: identical arithmetic per pair.
template <typename Term>
[[gnu::always_inline]] inline void lane_sum4(const float* a, const float* const* b, std::size_t n, Term term,
                                             float* out) noexcept {
  float acc[4][kLanes] = {};
  const float* b0 = b[0];
  const float* b1 = b[1];
  const float* b2 = b[2];
  const float* b3 = b[3];
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    for (std::size_t k = 0; k < kLanes; ++k) {
      const float x = a[i + k];
      acc[0][k] += term(x, b0[i + k]);
      acc[1][k] += term(x, b1[i + k]);
      acc[2][k] += term(x, b2[i + k]);
      acc[3][k] += term(x, b3[i + k]);
    }
  }
  float tail[4] = {};
  for (; i < n; ++i) {
    tail[0] += term(a[i], b0[i]);
    tail[1] += term(a[i], b1[i]);
    tail[2] += term(a[i], b2[i]);
    tail[3] += term(a[i], b3[i]);
  }
  for (int r = 0; r < 4; ++r) {
    float s = 0.0f;
    for (std::size_t k = 0; k < kLanes; ++k) s += acc[r][k];
    out[r] = s + tail[r];
  }
}

struct MinTerm {
  float operator()(float x, float y) const noexcept { return y < x ? y : x; }
};
struct ProductTerm {
  float operator()(float x, float y) const noexcept { return x * y; }
};
struct SquaredDifferenceTerm {
  float operator()(float x, float y) const noexcept {
    const float t = x - y;
    return t * t;
  }
};
struct Chi2Term {
  float operator()(float x, float y) const noexcept {
    // Division done unconditionally on a safe denominator so that the loop
    // stays branch-free (vectorisable under the default -ftrapping-math).
    const float s = x + y;
    const float q = (2.0f * x * y) / (s > 0.0f ? s : 1.0f);
    return s > 0.0f ? q : 0.0f;
  }
};

}  // namespace

std::string to_string(KernelKind kind) {
  switch (kind) {
    case KernelKind::linear: return "linear";
    case KernelKind::hik: return "hik";
    case KernelKind::rbf: return "rbf";
    case KernelKind::chi2: return "chi2";
  }
  return "unknown";
}

KernelKind kernel_kind_from_string(std::string_view name) {
  for (KernelKind k : {KernelKind::linear, KernelKind::hik, KernelKind::rbf, KernelKind::chi2}) {
    if (name == to_string(k)) return k;
  }
  throw std::invalid_argument("kernel_kind_from_string: unknown kernel '" + std::string(name) +
                              "' (expected linear, hik, rbf or chi2)");
}

void KernelParams::validate() const {
  if (kind == KernelKind::rbf && !(std::isfinite(gamma) && gamma > 0.0)) {
    throw std::invalid_argument("KernelParams: RBF gamma must be finite and > 0, got " + std::to_string(gamma));
  }
}

CENTRIST_MULTIVERSION
float hik(const float* a, const float* b, std::size_t n) noexcept { return lane_sum(a, b, n, MinTerm{}); }

CENTRIST_MULTIVERSION
float dot(const float* a, const float* b, std::size_t n) noexcept { return lane_sum(a, b, n, ProductTerm{}); }

CENTRIST_MULTIVERSION
float squared_distance(const float* a, const float* b, std::size_t n) noexcept {
  return lane_sum(a, b, n, SquaredDifferenceTerm{});
}

float rbf(const float* a, const float* b, std::size_t n, double gamma) noexcept {
  return static_cast<float>(std::exp(-gamma * static_cast<double>(squared_distance(a, b, n))));
}

CENTRIST_MULTIVERSION
float chi2(const float* a, const float* b, std::size_t n) noexcept { return lane_sum(a, b, n, Chi2Term{}); }

namespace {

CENTRIST_MULTIVERSION
void hik_x4(const float* a, const float* const* b, std::size_t n, float* out) noexcept { lane_sum4(a, b, n, MinTerm{}, out); }
CENTRIST_MULTIVERSION
void dot_x4(const float* a, const float* const* b, std::size_t n, float* out) noexcept { lane_sum4(a, b, n, ProductTerm{}, out); }
CENTRIST_MULTIVERSION
void squared_distance_x4(const float* a, const float* const* b, std::size_t n, float* out) noexcept {
  lane_sum4(a, b, n, SquaredDifferenceTerm{}, out);
}
CENTRIST_MULTIVERSION
void chi2_x4(const float* a, const float* const* b, std::size_t n, float* out) noexcept { lane_sum4(a, b, n, Chi2Term{}, out); }

}  // namespace

CENTRIST_MULTIVERSION
void hik_u8_x4(const std::uint8_t* a, const std::uint8_t* const* b, std::size_t n, std::uint32_t* out) noexcept {
  constexpr std::size_t L = 32;
  std::uint32_t total[4] = {};
  const std::uint8_t* b0 = b[0];
  const std::uint8_t* b1 = b[1];
  const std::uint8_t* b2 = b[2];
  const std::uint8_t* b3 = b[3];
  std::size_t i = 0;
  const std::size_t whole = n - n % L;
  while (i < whole) {
    // At most 8192 entries per block: a 16-bit lane sums <= 256 values <= 255.
    const std::size_t stop = std::min(whole, i + 8192);
    std::uint16_t acc[4][L] = {};
    for (; i < stop; i += L) {
      for (std::size_t k = 0; k < L; ++k) {
        const std::uint8_t x = a[i + k];
        acc[0][k] = static_cast<std::uint16_t>(acc[0][k] + std::min(x, b0[i + k]));
        acc[1][k] = static_cast<std::uint16_t>(acc[1][k] + std::min(x, b1[i + k]));
        acc[2][k] = static_cast<std::uint16_t>(acc[2][k] + std::min(x, b2[i + k]));
        acc[3][k] = static_cast<std::uint16_t>(acc[3][k] + std::min(x, b3[i + k]));
      }
    }
    for (int r = 0; r < 4; ++r)
      for (std::size_t k = 0; k < L; ++k) total[r] += acc[r][k];
  }
  for (; i < n; ++i) {
    total[0] += std::min(a[i], b0[i]);
    total[1] += std::min(a[i], b1[i]);
    total[2] += std::min(a[i], b2[i]);
    total[3] += std::min(a[i], b3[i]);
  }
  for (int r = 0; r < 4; ++r) out[r] = total[r];
}

std::uint32_t hik_u8(const std::uint8_t* a, const std::uint8_t* b, std::size_t n) noexcept {
  const std::uint8_t* bs[4] = {b, b, b, b};
  std::uint32_t out[4];
  hik_u8_x4(a, bs, n, out);
  return out[0];
}

void kernel_values_x4(const KernelParams& params, const float* a, const float* const* b, std::size_t n,
                      float* out) noexcept {
  switch (params.kind) {
    case KernelKind::linear: dot_x4(a, b, n, out); return;
    case KernelKind::hik: hik_x4(a, b, n, out); return;
    case KernelKind::chi2: chi2_x4(a, b, n, out); return;
    case KernelKind::rbf:
      squared_distance_x4(a, b, n, out);
      for (int r = 0; r < 4; ++r) out[r] = static_cast<float>(std::exp(-params.gamma * static_cast<double>(out[r])));
      return;
  }
}

float kernel_value(const KernelParams& params, const float* a, const float* b, std::size_t n) noexcept {
  switch (params.kind) {
    case KernelKind::linear: return dot(a, b, n);
    case KernelKind::hik: return hik(a, b, n);
    case KernelKind::rbf: return rbf(a, b, n, params.gamma);
    case KernelKind::chi2: return chi2(a, b, n);
  }
  return 0.0f;
}

void kernel_row_range(const KernelParams& params, const float* q, const RowsRef& X, std::size_t begin, std::size_t end,
                      float* out) noexcept {
  const auto cols = static_cast<std::size_t>(X.cols());
  std::size_t j = begin;
  for (; j + 4 <= end; j += 4) {
    const float* b[4];
    for (std::size_t r = 0; r < 4; ++r) b[r] = X.row(static_cast<Eigen::Index>(j + r)).data();
    kernel_values_x4(params, q, b, cols, out + j);
  }
  for (; j < end; ++j) out[j] = kernel_value(params, q, X.row(static_cast<Eigen::Index>(j)).data(), cols);
}

void kernel_row(const KernelParams& params, const float* q, const RowsRef& X, float* out) {
  params.validate();
  const auto rows = static_cast<std::size_t>(X.rows());
  const auto cols = static_cast<std::size_t>(X.cols());
  const auto body = [&](std::size_t begin, std::size_t end) { kernel_row_range(params, q, X, begin, end, out); };
  // Below ~256k multiply-adds a task costs more than it saves.
  if (rows * std::max<std::size_t>(cols, 1) < (std::size_t{1} << 18)) {
    body(0, rows);
    return;
  }
  const std::size_t grain = std::max<std::size_t>(1, (std::size_t{1} << 15) / std::max<std::size_t>(cols, 1));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
}

}  // namespace centrist::kernels
