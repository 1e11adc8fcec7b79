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
option(CENTRIST_NATIVE "Optimise for the build machine (-march=native)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CentristWarnings)
include(GNUInstallDirs)

if(CENTRIST_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS serialization)
find_package(Flann REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 REQUIRED)

# Libraries in dependency order (ARCHITECTURE.md): core <- kernels <-
# codebook <- classifiers <- tools.
foreach(module core kernels codebook classifiers tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

if(CENTRIST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CENTRIST_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
