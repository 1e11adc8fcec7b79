configure_file(centrist_version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/centrist_version.hpp @ONLY)

centrist_library(core
  atomic_file.cpp
  census_transform.cpp
  centrist.cpp
  checksum.cpp
  clock.cpp
  collective.cpp
  dataset.cpp
  dense_grid.cpp
  describe.cpp
  file_bytes.cpp
  image.cpp
  image_input.cpp
  isa_kernels.cpp
  memory.cpp
  model_file.cpp
  peak_memory.cpp
  progress.cpp
  spill_file.cpp
  spatial_pyramid.cpp
  text_format.cpp
  working_resolution.cpp
)
target_include_directories(centrist_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
target_link_libraries(centrist_core PUBLIC
  opencv_core opencv_imgproc opencv_imgcodecs Eigen3::Eigen TBB::tbb Boost::serialization
  PRIVATE ZLIB::ZLIB)
target_include_directories(centrist_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# Spatial PACT: pyramid levels + block CENTRIST, zero-mean PCA, encoder.
target_sources(centrist_core PRIVATE
  pact_levels.cpp
  pca.cpp
  spatial_pact.cpp
)
# The hot loops of the census transform and dense CENTRIST, once per
# instruction-set level (isa_kernels.hpp, cmake/CentristIsa.cmake).
include(CentristIsa)
centrist_isa_objects(centrist_core
  isa/census_kernels.cpp
  isa/dense_kernels.cpp
  isa/level_table.cpp
)
