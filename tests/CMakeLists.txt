find_package(GTest REQUIRED)
include(GoogleTest)

# Where tests look for the 15-scene images; tests that need them skip with a
# message when the folder is absent. Overridable at run time with the
# CENTRIST_SCENE15 environment variable.
set(CENTRIST_SCENE15_DIR "${PROJECT_SOURCE_DIR}/../shared/datasets/scene15" CACHE PATH
    "15-scene dataset used by the tests that need real images")

add_library(centrist_test_support STATIC support/test_support.cpp support/thread_ranks.cpp)
target_include_directories(centrist_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(centrist_test_support PUBLIC centrist::core GTest::gtest)
target_compile_definitions(centrist_test_support PRIVATE
  CENTRIST_SCENE15_DIR="${CENTRIST_SCENE15_DIR}"
  CENTRIST_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  CENTRIST_BINARY_DIR="${PROJECT_BINARY_DIR}")
centrist_target_defaults(centrist_test_support)

# centrist_add_test_suite(<name> <sources...> LIBS <libs...>)
function(centrist_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE centrist_test_support GTest::gtest_main ${ARG_LIBS})
  centrist_target_defaults(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# centrist_add_isa_runs(<suite> <library>): runs the suite's tests again
# once per instruction-set level compiled into <library>, with CENTRIST_ISA
# set (names get the suffix .<level>); on a machine without a level the run
# is clamped to what it has, and the IsaSelection test of that run skips.
function(centrist_add_isa_runs suite library)
  get_target_property(levels ${library} CENTRIST_ISA_LEVELS)
  list(LENGTH levels count)
  if(count LESS 2)
    return()
  endif()
  foreach(level ${levels})
    gtest_discover_tests(${suite} TEST_SUFFIX .${level} DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 600 ENVIRONMENT CENTRIST_ISA=${level})
  endforeach()
endfunction()

foreach(module core kernels codebook classifiers tools)
  add_subdirectory(${module})
endforeach()

# The per-level kernel objects define nothing outside their level's
# namespace (core/simd.hpp explains why that matters).
if(UNIX)
  foreach(library centrist_core centrist_kernels)
    get_target_property(levels ${library} CENTRIST_ISA_LEVELS)
    foreach(level ${levels})
      add_test(NAME isa_symbols.${library}.${level}
               COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/support/check_isa_symbols.sh ${level}
                       "$<TARGET_OBJECTS:${library}_${level}>")
    endforeach()
  endforeach()
endif()

if(CENTRIST_PYTHON)
  add_subdirectory(python)  # pytest suites of the Python module
endif()
