centrist_add_test_suite(centrist_kernels_tests
  fast_hik_test.cpp
  hik_tables_test.cpp
  isa_levels_test.cpp
  kernel_functions_test.cpp
  kernel_matrix_test.cpp
  sparse_rows_test.cpp
  LIBS centrist::kernels)
centrist_add_isa_runs(centrist_kernels_tests centrist_kernels)
