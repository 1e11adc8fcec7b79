# centrist::kernels: kernel functions, kernel matrices (dense and sparse) and
# the fast HIK sum evaluators. Pure maths on float rows: Eigen and TBB only
# (core/simd.hpp is a header-only macro).
add_library(centrist_kernels
  fast_hik.cpp
  hik_table.cpp
  kernel_functions.cpp
  kernel_matrix.cpp
  sparse_kernels.cpp
  sparse_rows.cpp
)
add_library(centrist::kernels ALIAS centrist_kernels)
target_include_directories(centrist_kernels PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/centrist>)
target_link_libraries(centrist_kernels PUBLIC Eigen3::Eigen TBB::tbb)
centrist_target_defaults(centrist_kernels)
# No fused multiply-add contraction: the AVX2/AVX-512 clones of the kernel
# loops (core/simd.hpp) and the 4-pair variants must give the same bits as
# the baseline code.
target_compile_options(centrist_kernels PRIVATE -ffp-contract=off)
