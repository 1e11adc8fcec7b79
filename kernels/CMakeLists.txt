# centrist::kernels: kernel functions, kernel matrices (dense and sparse),
# the fast HIK sum evaluators, the integer HIK tables and the sparse-query
# kernels of the codebooks. Pure maths: Eigen and TBB only (core/isa.hpp
# and core/simd.hpp are header-only).
include(CentristIsa)

centrist_library(kernels
  fast_hik.cpp
  hik_table.cpp
  hik_tables.cpp
  isa_kernels.cpp
  kernel_functions.cpp
  kernel_matrix.cpp
  sparse_dot.cpp
  sparse_kernels.cpp
  sparse_rows.cpp
)
target_link_libraries(centrist_kernels PUBLIC Eigen3::Eigen TBB::tbb)
# No fused multiply-add contraction: float loops give the same bits at
# every instruction-set level (the per-level sources get the same flag).
target_compile_options(centrist_kernels PRIVATE -ffp-contract=off)
# The hot loops, once per instruction-set level (isa_kernels.hpp).
centrist_isa_objects(centrist_kernels
  isa/lane_kernels.cpp
  isa/level_table.cpp
  isa/pair_kernels.cpp
  isa/query_kernels.cpp
  isa/table_kernels.cpp
)
