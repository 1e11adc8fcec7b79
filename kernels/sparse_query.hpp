// One sparse integer query of the HIK tables and the sparse-dot kernels: a
// preprocessed CENTRIST patch, nnz entries (bins[t], values[t]) with bins
// ascending (< 256) and values > 0 (codebook/patch_set.hpp).
#pragma once

#include <cstddef>
#include <cstdint>

namespace centrist::kernels {

struct SparseQuery {
  const std::uint8_t* bins = nullptr;
  const std::uint16_t* values = nullptr;
  int nnz = 0;
};

/// n sparse queries in one layout, for sparse_dot_many (sparse_dot.hpp):
/// query q has the entries [offsets[q], offsets[q+1]) of bins and values,
/// the values as floats (the same integers: no conversion per pass).
struct DotQueries {
  const std::uint8_t* bins = nullptr;
  const float* values = nullptr;
  const std::uint32_t* offsets = nullptr;  // n + 1
  std::size_t n = 0;
};

}  // namespace centrist::kernels
