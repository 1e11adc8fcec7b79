# Benchmarks: Google Benchmark micro-benchmarks of the hot kernels and
# side-by-side comparison programs against peer libraries (OpenCV, VLFeat,
# LIBSVM, FLANN). Peers are optional: a comparison whose library is missing
# is skipped with a message. See benchmarks/README.md.
find_package(benchmark REQUIRED)

# Optional peers, found once here for every module's benchmarks.
find_package(OpenCV QUIET COMPONENTS ml features2d)
set(CENTRIST_HAVE_OPENCV_ML ${OpenCV_FOUND})
find_path(VLFEAT_INCLUDE_DIR vl/kmeans.h)
find_library(VLFEAT_LIBRARY vl)
if(VLFEAT_INCLUDE_DIR AND VLFEAT_LIBRARY)
  add_library(centrist_peer_vlfeat INTERFACE)
  target_include_directories(centrist_peer_vlfeat SYSTEM INTERFACE ${VLFEAT_INCLUDE_DIR})
  target_link_libraries(centrist_peer_vlfeat INTERFACE ${VLFEAT_LIBRARY})
  set(CENTRIST_HAVE_VLFEAT ON)
else()
  message(STATUS "VLFeat not found: k-means comparisons against vl_kmeans are skipped (apt-get install libvlfeat-dev)")
  set(CENTRIST_HAVE_VLFEAT OFF)
endif()
find_path(LIBSVM_INCLUDE_DIR NAMES libsvm/svm.h svm.h)
find_library(LIBSVM_LIBRARY svm)
if(LIBSVM_INCLUDE_DIR AND LIBSVM_LIBRARY)
  add_library(centrist_peer_libsvm INTERFACE)
  target_include_directories(centrist_peer_libsvm SYSTEM INTERFACE ${LIBSVM_INCLUDE_DIR})
  target_link_libraries(centrist_peer_libsvm INTERFACE ${LIBSVM_LIBRARY})
  set(CENTRIST_HAVE_LIBSVM ON)
else()
  message(STATUS "LIBSVM not found: SVM comparisons against LIBSVM are skipped (apt-get install libsvm-dev)")
  set(CENTRIST_HAVE_LIBSVM OFF)
endif()

# Where benchmarks read 15-scene images from (also overridable at run time
# with CENTRIST_SCENE15).
set(CENTRIST_BENCH_SCENE15_DIR "${PROJECT_SOURCE_DIR}/../shared/datasets/scene15" CACHE PATH
    "15-scene dataset used by the benchmarks")

# centrist_add_benchmark(<name> <sources...> LIBS <libs...>)
function(centrist_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE CENTRIST_SCENE15_DIR="${CENTRIST_BENCH_SCENE15_DIR}")
  centrist_target_defaults(${name})
endfunction()

foreach(module core kernels codebook classifiers pipeline tools python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
