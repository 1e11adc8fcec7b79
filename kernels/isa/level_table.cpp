// The table of one level (compiled once per level).
#include "core/simd.hpp"
#include "kernels/isa_kernels.hpp"

namespace centrist::kernels::detail::CENTRIST_ISA_NAME {

void add_pair_kernels(IsaKernels& table) noexcept;   // pair_kernels.cpp
void add_query_kernels(IsaKernels& table) noexcept;  // query_kernels.cpp
void add_table_kernels(IsaKernels& table) noexcept;  // table_kernels.cpp
void add_lane_kernels(IsaKernels& table) noexcept;   // lane_kernels.cpp

const IsaKernels& level_kernels() noexcept {
  return simd::level_table<IsaKernels>({add_pair_kernels, add_query_kernels, add_table_kernels, add_lane_kernels});
}

}  // namespace centrist::kernels::detail::CENTRIST_ISA_NAME
