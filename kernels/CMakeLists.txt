# centrist::kernels: kernel functions, kernel matrices (dense and sparse),
# the fast HIK sum evaluators, the integer HIK tables and the sparse-query
# kernels of the codebooks. Pure maths: Eigen and TBB only (core/isa.hpp
# and core/simd.hpp are header-only).
include(CentristIsa)

add_library(centrist_kernels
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
add_library(centrist::kernels ALIAS centrist_kernels)
target_include_directories(centrist_kernels PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/centrist>)
target_link_libraries(centrist_kernels PUBLIC Eigen3::Eigen TBB::tbb)
centrist_target_defaults(centrist_kernels)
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
