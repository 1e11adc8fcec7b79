// The hot loops of core/ (census transform, dense CENTRIST), one table of
// functions per instruction-set level (core/isa.hpp). The level sources are
// in core/isa/ and are compiled once per level; isa_kernels() returns the
// table of the level chosen at start-up, isa_kernels(level) any level this
// machine can run (the tests compare them). Internal to core/: callers use
// census_transform.hpp and dense_grid.hpp.
//
// Every entry is element-wise on integers (or, for the variances, the same
// double operations per element), so every level gives the same bits.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/isa.hpp"

namespace centrist::core::detail {

struct IsaKernels {
  IsaLevel level;
  /// Census values of n pixels of one row (census_transform.cpp): up, mid,
  /// down are the rows above, at and below, each starting one pixel left.
  void (*census_row)(const std::uint8_t* up, const std::uint8_t* mid, const std::uint8_t* down, std::uint8_t* out,
                     int n) noexcept;
  // dst = a + b and dst += a for the three count widths of dense_grid.cpp.
  void (*add2_u8)(std::uint8_t* dst, const std::uint8_t* a, const std::uint8_t* b, std::size_t n) noexcept;
  void (*add2_u8_u16)(std::uint16_t* dst, const std::uint8_t* a, const std::uint8_t* b, std::size_t n) noexcept;
  void (*add2_u16)(std::uint16_t* dst, const std::uint16_t* a, const std::uint16_t* b, std::size_t n) noexcept;
  void (*add_into_u8)(std::uint8_t* dst, const std::uint8_t* a, std::size_t n) noexcept;
  void (*add_into_u8_u16)(std::uint16_t* dst, const std::uint8_t* a, std::size_t n) noexcept;
  void (*add_into_u16)(std::uint16_t* dst, const std::uint16_t* a, std::size_t n) noexcept;
  /// hs[i] = cells[i] + cells[i + 256], cells[i] = 0, i < n.
  void (*add_pairs_and_clear)(std::uint8_t* hs, std::uint8_t* cells, std::size_t n) noexcept;
  /// sum[i] += g[i], sq[i] += g[i]^2.
  void (*add_pixel_moments)(const std::uint8_t* g, std::uint32_t* sum, std::uint32_t* sq, std::size_t n) noexcept;
  /// Pixel sums and sums of squares of the 8 cells of 8x8 pixels of a 64 x 8 block at g.
  void (*cell_moments_8x8)(const std::uint8_t* g, std::size_t stride, std::uint32_t* sum, std::uint32_t* sq) noexcept;
  /// out[i] = variance of `count` pixels of sums sum[i], sum_sq[i] (as variance_of in dense_grid.cpp).
  void (*variances_of)(const std::uint32_t* sum, const std::uint32_t* sum_sq, double count, float* out,
                       std::size_t n) noexcept;
};

/// The table of the level chosen at start-up (isa_level()).
const IsaKernels& isa_kernels();

/// The table of `level`. @throws std::invalid_argument when this machine cannot run it.
const IsaKernels& isa_kernels(IsaLevel level);

}  // namespace centrist::core::detail
