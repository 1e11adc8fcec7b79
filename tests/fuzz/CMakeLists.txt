# libFuzzer targets (clang only): configure a separate build with
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCENTRIST_FUZZ=ON
# and run scripts/fuzz.sh, which generates the seed corpus and runs each
# target for a bounded time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CENTRIST_FUZZ needs clang (libFuzzer): CC=clang CXX=clang++")
endif()

# centrist_add_fuzzer(<name> <source> LIBS <libs...>)
function(centrist_add_fuzzer name source)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
endfunction()

centrist_add_fuzzer(fuzz_image fuzz_image.cpp LIBS centrist::core)
if(TARGET centrist_pipeline)
  centrist_add_fuzzer(fuzz_model_load fuzz_model_load.cpp LIBS centrist_pipeline)
endif()

add_executable(make_fuzz_seeds make_fuzz_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE centrist::core)
if(TARGET centrist_pipeline)
  target_link_libraries(make_fuzz_seeds PRIVATE centrist_pipeline)
  target_compile_definitions(make_fuzz_seeds PRIVATE CENTRIST_HAVE_MODEL=1)
endif()
