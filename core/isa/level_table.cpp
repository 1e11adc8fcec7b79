// The table of one level (compiled once per level).
#include "core/isa_kernels.hpp"
#include "core/simd.hpp"

namespace centrist::core::detail::CENTRIST_ISA_NAME {

void add_census_kernels(IsaKernels& table) noexcept;  // census_kernels.cpp
void add_dense_kernels(IsaKernels& table) noexcept;   // dense_kernels.cpp

const IsaKernels& level_kernels() noexcept {
  return simd::level_table<IsaKernels>({add_census_kernels, add_dense_kernels});
}

}  // namespace centrist::core::detail::CENTRIST_ISA_NAME
