cmake_minimum_required(VERSION 3.20)
project(centrist VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Scene classification with the CENTRIST descriptor")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CENTRIST_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CENTRIST_BUILD_BENCHMARKS "Build benchmarks/ (Google Benchmark, peer comparisons)" ON)
option(CENTRIST_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(CENTRIST_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
option(CENTRIST_NATIVE "Optimise for the build machine (-march=native)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CentristWarnings)
include(GNUInstallDirs)

if(CENTRIST_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(CENTRIST_FUZZ)
  # Instrument our libraries for coverage; the fuzz targets link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS serialization)
find_package(Flann REQUIRED)
find_package(ZLIB REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 REQUIRED)
include(CentristPython)  # CENTRIST_PYTHON, the interpreter, pybind11
# MPI (Open MPI from libopenmpi-dev): the `centrist` program splits its work
# over the ranks of an mpirun / srun job (tools/mpi). Off: one process, as
# every run without mpirun is anyway.
# Only the C API (the deprecated C++ bindings stay out).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
option(CENTRIST_MPI "Run the centrist program's commands over MPI ranks (needs MPI)" ${MPI_CXX_FOUND})
if(CENTRIST_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "CENTRIST_MPI=ON but no MPI was found (Debian: apt-get install libopenmpi-dev openmpi-bin)")
endif()

# Libraries in dependency order (ARCHITECTURE.md): core <- kernels <-
# codebook <- classifiers <- tools.
foreach(module core kernels codebook classifiers tools)
  add_subdirectory(${module})
endforeach()

# Synthetic data sets shared by the tests and the benchmarks (not part of
# the installed libraries).
if(CENTRIST_BUILD_TESTS OR CENTRIST_BUILD_BENCHMARKS)
  add_subdirectory(tests/support)
endif()
if(CENTRIST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CENTRIST_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(CENTRIST_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# ---- install + package config: find_package(centrist) / centrist::centrist ----
include(CMakePackageConfigHelpers)
set(centrist_libraries centrist_core centrist_kernels centrist_codebook centrist_classifiers centrist_pipeline)
add_library(centrist_all INTERFACE)
set_target_properties(centrist_all PROPERTIES EXPORT_NAME centrist)
target_link_libraries(centrist_all INTERFACE ${centrist_libraries})
add_library(centrist::centrist ALIAS centrist_all)

foreach(lib ${centrist_libraries})
  string(REPLACE "centrist_" "" short ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${short})
endforeach()
install(TARGETS ${centrist_libraries} centrist_all EXPORT centristTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/centrist)
foreach(module core kernels codebook classifiers)
  install(DIRECTORY ${module}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/centrist/${module}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/core/generated/centrist_version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/centrist)
set(centrist_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/centrist)
install(EXPORT centristTargets NAMESPACE centrist:: DESTINATION ${centrist_cmake_dir})
configure_package_config_file(cmake/centristConfig.cmake.in
  ${PROJECT_BINARY_DIR}/centristConfig.cmake INSTALL_DESTINATION ${centrist_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/centristConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/centristConfig.cmake ${PROJECT_BINARY_DIR}/centristConfigVersion.cmake
        cmake/FindFlann.cmake DESTINATION ${centrist_cmake_dir})
