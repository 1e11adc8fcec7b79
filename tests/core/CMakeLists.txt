centrist_add_test_suite(centrist_core_tests
  census_transform_rows_test.cpp
  census_transform_test.cpp
  clock_test.cpp
  dataset_test.cpp
  dense_grid_fast_path_test.cpp
  dense_grid_test.cpp
  image_input_test.cpp
  image_test.cpp
  memory_test.cpp
  model_file_test.cpp
  spatial_pyramid_test.cpp
  truncated_jpeg_test.cpp
  working_resolution_test.cpp
  LIBS centrist::core)

# Spatial PACT.
centrist_add_test_suite(centrist_pact_tests
  pact_levels_test.cpp
  pca_test.cpp
  spatial_pact_test.cpp
  LIBS centrist::core)
