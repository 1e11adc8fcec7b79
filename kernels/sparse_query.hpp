// One sparse integer query of the HIK tables and the sparse-dot kernels: a
// preprocessed CENTRIST patch, nnz entries (bins[t], values[t]) with bins
// ascending (< 256) and values > 0 (codebook/patch_set.hpp).
#pragma once

#include <cstdint>

namespace centrist::kernels {

struct SparseQuery {
  const std::uint8_t* bins = nullptr;
  const std::uint16_t* values = nullptr;
  int nnz = 0;
};

}  // namespace centrist::kernels
