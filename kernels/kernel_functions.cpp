#include "kernels/kernel_functions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/enum_names.hpp"
#include "kernels/isa_kernels.hpp"

namespace centrist::kernels {

using detail::isa_kernels;

CENTRIST_ENUM_NAMES(KernelKind, kernel_kind_from_string, "kernel",
                    {KernelKind::linear, "linear"}, {KernelKind::hik, "hik"}, {KernelKind::rbf, "rbf"},
                    {KernelKind::chi2, "chi2"})

void KernelParams::validate() const {
  if (kind == KernelKind::rbf && !(std::isfinite(gamma) && gamma > 0.0)) {
    throw std::invalid_argument("KernelParams: RBF gamma must be finite and > 0, got " + std::to_string(gamma));
  }
}

float hik(const float* a, const float* b, std::size_t n) noexcept { return isa_kernels().hik(a, b, n); }

float dot(const float* a, const float* b, std::size_t n) noexcept { return isa_kernels().dot(a, b, n); }

float squared_distance(const float* a, const float* b, std::size_t n) noexcept {
  return isa_kernels().squared_distance(a, b, n);
}

float l1_distance(const float* a, const float* b, std::size_t n) noexcept {
  return isa_kernels().l1_distance(a, b, n);
}

float rbf(const float* a, const float* b, std::size_t n, double gamma) noexcept {
  return static_cast<float>(std::exp(-gamma * static_cast<double>(squared_distance(a, b, n))));
}

float chi2(const float* a, const float* b, std::size_t n) noexcept { return isa_kernels().chi2(a, b, n); }

void hik_u8_x4(const std::uint8_t* a, const std::uint8_t* const* b, std::size_t n, std::uint32_t* out) noexcept {
  isa_kernels().hik_u8_x4(a, b, n, out);
}

std::uint32_t hik_u8(const std::uint8_t* a, const std::uint8_t* b, std::size_t n) noexcept {
  const std::uint8_t* bs[4] = {b, b, b, b};
  std::uint32_t out[4];
  hik_u8_x4(a, bs, n, out);
  return out[0];
}

std::uint32_t hik_u16(const std::uint16_t* a, const std::uint16_t* b, std::size_t n) noexcept {
  return isa_kernels().hik_u16(a, b, n);
}

std::uint32_t dot_u16(const std::uint16_t* a, const std::uint16_t* b, std::size_t n) noexcept {
  return isa_kernels().dot_u16(a, b, n);
}

void kernel_values_x4(const KernelParams& params, const float* a, const float* const* b, std::size_t n,
                      float* out) noexcept {
  const detail::IsaKernels& k = isa_kernels();
  switch (params.kind) {
    case KernelKind::linear: k.dot_x4(a, b, n, out); return;
    case KernelKind::hik: k.hik_x4(a, b, n, out); return;
    case KernelKind::chi2: k.chi2_x4(a, b, n, out); return;
    case KernelKind::rbf:
      k.squared_distance_x4(a, b, n, out);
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
