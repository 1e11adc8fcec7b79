centrist_add_test_suite(centrist_kernels_tests
  fast_hik_test.cpp
  kernel_functions_test.cpp
  kernel_matrix_test.cpp
  sparse_rows_test.cpp
  LIBS centrist::kernels)
