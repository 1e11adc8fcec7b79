# centrist_isa_objects(<target> <source>...): compiles the sources once per
# instruction-set level of core/isa.hpp and adds the objects to <target>.
#
# x86-64: sse4 (-march=x86-64-v2), avx2 (-march=x86-64-v3: AVX2, FMA, BMI2)
# and avx512 (-march=x86-64-v4, 512-bit vectors preferred); elsewhere (or
# with CENTRIST_NO_MULTIVERSION) one `generic` build with the target's own
# flags. Each compilation defines CENTRIST_ISA_NAME to the level's name (the
# namespace its functions go into) and CENTRIST_ISA_<NAME>. The sources must
# not depend on the target's other sources being compiled the same way: they
# are the per-level kernels, reached through a dispatch table.
#
# Every level is compiled without floating-point contraction, so that a
# multiply-add gives the same bits whether or not the level has FMA.
include_guard(GLOBAL)

option(CENTRIST_NO_MULTIVERSION "Compile the hot loops once, at the baseline level only" OFF)

function(centrist_isa_objects target)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT CENTRIST_NO_MULTIVERSION)
    set(levels sse4 avx2 avx512)
  else()
    set(levels generic)
  endif()
  set(flags_sse4 -march=x86-64-v2)
  set(flags_avx2 -march=x86-64-v3)
  set(flags_avx512 -march=x86-64-v4 -mprefer-vector-width=512)
  set(flags_generic)
  if(CENTRIST_NATIVE AND levels STREQUAL "generic")
    set(flags_generic -march=native)
  endif()
  get_target_property(links ${target} LINK_LIBRARIES)
  foreach(level ${levels})
    set(objects ${target}_${level})
    add_library(${objects} OBJECT ${ARGN})
    string(TOUPPER ${level} upper)
    target_compile_definitions(${objects} PRIVATE CENTRIST_ISA_NAME=${level} CENTRIST_ISA_${upper}=1
                                                  $<$<BOOL:${CENTRIST_NO_MULTIVERSION}>:CENTRIST_NO_MULTIVERSION>)
    target_compile_options(${objects} PRIVATE -Wall -Wextra -Wpedantic ${flags_${level}} -ffp-contract=off)
    target_include_directories(${objects} PRIVATE ${PROJECT_SOURCE_DIR})
    if(links)
      target_link_libraries(${objects} PRIVATE ${links})  # their include folders and definitions
    endif()
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:${objects}>)
  endforeach()
  if(CENTRIST_NO_MULTIVERSION)
    target_compile_definitions(${target} PUBLIC CENTRIST_NO_MULTIVERSION)
  endif()
  set_property(TARGET ${target} PROPERTY CENTRIST_ISA_LEVELS ${levels})
endfunction()
