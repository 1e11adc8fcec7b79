# centrist_target_defaults(<target>): warnings and optimisation flags set per
# target (not globally), so that third-party code is not affected.
function(centrist_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CENTRIST_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  else()
    # x86-64-v2 (SSE4.2, POPCNT) runs on every x86-64 machine of the last
    # decade; hot loops are written so that GCC vectorises them at this level.
    if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
      target_compile_options(${target} PRIVATE -march=x86-64-v2)
    endif()
  endif()
endfunction()

# centrist_library(<name> <source>...): the library centrist_<name> and its
# alias centrist::<name>, with the include root every library shares (the
# project folder in the build tree, include/centrist when installed) and
# the target defaults above.
function(centrist_library name)
  add_library(centrist_${name} ${ARGN})
  add_library(centrist::${name} ALIAS centrist_${name})
  target_include_directories(centrist_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/centrist>)
  centrist_target_defaults(centrist_${name})
endfunction()
