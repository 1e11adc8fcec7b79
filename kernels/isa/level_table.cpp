// The table of one level (compiled once per level).
#include "core/isa.hpp"
#include "kernels/isa/level.hpp"

namespace centrist::kernels::detail::CENTRIST_ISA_NAME {
namespace {

IsaKernels make_table() noexcept {
  IsaKernels t{};
  t.level = core::IsaLevel::CENTRIST_ISA_NAME;
  add_pair_kernels(t);
  add_query_kernels(t);
  add_table_kernels(t);
  return t;
}

}  // namespace

const IsaKernels& level_kernels() noexcept {
  static const IsaKernels table = make_table();  // on first use: safe from other static initialisers
  return table;
}

}  // namespace centrist::kernels::detail::CENTRIST_ISA_NAME
