// What each per-level source of kernels/isa/ contributes to its level's
// table (kernels/isa_kernels.hpp). Every declaration sits in the level's
// namespace (CENTRIST_ISA_NAME, core/simd.hpp explains why).
#pragma once

#include "kernels/isa_kernels.hpp"

#ifndef CENTRIST_ISA_NAME
#error "kernels/isa/level.hpp is for the per-level sources (compiled by centrist_isa_objects)"
#endif

namespace centrist::kernels::detail::CENTRIST_ISA_NAME {

void add_pair_kernels(IsaKernels& table) noexcept;   // pair_kernels.cpp
void add_query_kernels(IsaKernels& table) noexcept;  // query_kernels.cpp
void add_table_kernels(IsaKernels& table) noexcept;  // table_kernels.cpp
/// The complete table of this level (level_table.cpp).
const IsaKernels& level_kernels() noexcept;

}  // namespace centrist::kernels::detail::CENTRIST_ISA_NAME
