centrist_add_test_suite(centrist_core_tests
  clock_test.cpp
  dataset_test.cpp
  enum_names_test.cpp
  file_bytes_test.cpp
  image_input_test.cpp
  image_test.cpp
  memory_test.cpp
  model_file_test.cpp
  random_test.cpp
  spatial_pyramid_test.cpp
  truncated_jpeg_test.cpp
  working_resolution_test.cpp
  LIBS centrist::core)

# The hot loops of core (census transform, dense CENTRIST), also run once
# per instruction-set level.
centrist_add_test_suite(centrist_core_simd_tests
  census_transform_rows_test.cpp
  census_transform_test.cpp
  dense_grid_fast_path_test.cpp
  dense_grid_test.cpp
  isa_levels_test.cpp
  known_answer_test.cpp
  LIBS centrist::core)
centrist_add_isa_runs(centrist_core_simd_tests centrist_core)

# Spatial PACT.
centrist_add_test_suite(centrist_pact_tests
  pact_levels_test.cpp
  pca_test.cpp
  spatial_pact_test.cpp
  LIBS centrist::core)
