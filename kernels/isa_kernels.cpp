#include "kernels/isa_kernels.hpp"

namespace centrist::kernels::detail {

CENTRIST_ISA_LEVEL_TABLES(IsaKernels);

const IsaKernels& isa_kernels(core::IsaLevel level) { return core::isa_table(kLevelTables, level); }

const IsaKernels& isa_kernels() {
  static const IsaKernels& active = isa_kernels(core::isa_level());
  return active;
}

}  // namespace centrist::kernels::detail
