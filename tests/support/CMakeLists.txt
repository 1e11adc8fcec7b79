# centrist_synthetic_data: bag-of-words pyramids and Gaussian blobs with the
# shapes of the real features, generated from a seed (synthetic_data.hpp).
# No GoogleTest, so that the benchmarks can link it too.
add_library(centrist_synthetic_data STATIC synthetic_data.cpp)
target_include_directories(centrist_synthetic_data PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(centrist_synthetic_data PUBLIC centrist::kernels centrist::core)
centrist_target_defaults(centrist_synthetic_data)
