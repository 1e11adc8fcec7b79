// The table of one level (compiled once per level).
#include "core/isa/level.hpp"

namespace centrist::core::detail::CENTRIST_ISA_NAME {
namespace {

IsaKernels make_table() noexcept {
  IsaKernels t{};
  t.level = IsaLevel::CENTRIST_ISA_NAME;
  add_census_kernels(t);
  add_dense_kernels(t);
  return t;
}

}  // namespace

const IsaKernels& level_kernels() noexcept {
  static const IsaKernels table = make_table();  // on first use: safe from other static initialisers
  return table;
}

}  // namespace centrist::core::detail::CENTRIST_ISA_NAME
