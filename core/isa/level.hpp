// What each per-level source of core/isa/ contributes to its level's table
// (core/isa_kernels.hpp). Every declaration sits in the level's namespace
// (CENTRIST_ISA_NAME, core/simd.hpp explains why).
#pragma once

#include "core/isa_kernels.hpp"

#ifndef CENTRIST_ISA_NAME
#error "core/isa/level.hpp is for the per-level sources (compiled by centrist_isa_objects)"
#endif

namespace centrist::core::detail::CENTRIST_ISA_NAME {

void add_census_kernels(IsaKernels& table) noexcept;  // census_kernels.cpp
void add_dense_kernels(IsaKernels& table) noexcept;   // dense_kernels.cpp
/// The complete table of this level (level_table.cpp).
const IsaKernels& level_kernels() noexcept;

}  // namespace centrist::core::detail::CENTRIST_ISA_NAME
