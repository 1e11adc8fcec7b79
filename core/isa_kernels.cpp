#include "core/isa_kernels.hpp"

namespace centrist::core::detail {

CENTRIST_ISA_LEVEL_TABLES(IsaKernels);

const IsaKernels& isa_kernels(IsaLevel level) { return isa_table(kLevelTables, level); }

const IsaKernels& isa_kernels() {
  static const IsaKernels& active = isa_kernels(isa_level());
  return active;
}

}  // namespace centrist::core::detail
