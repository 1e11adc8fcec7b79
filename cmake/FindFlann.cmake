# FindFlann: Debian's libflann-dev ships pkg-config files but no CMake
# package; this module wraps pkg-config into an imported target Flann::Flann.
# FLANN's C++ API is header-only apart from its LZ4 dependency.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(PC_FLANN QUIET flann)
endif()
find_path(Flann_INCLUDE_DIR flann/flann.hpp HINTS ${PC_FLANN_INCLUDE_DIRS})
find_library(Flann_LZ4_LIBRARY lz4)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Flann REQUIRED_VARS Flann_INCLUDE_DIR Flann_LZ4_LIBRARY)
if(Flann_FOUND AND NOT TARGET Flann::Flann)
  add_library(Flann::Flann INTERFACE IMPORTED)
  set_target_properties(Flann::Flann PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${Flann_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${Flann_LZ4_LIBRARY}")
endif()
mark_as_advanced(Flann_INCLUDE_DIR Flann_LZ4_LIBRARY)
