# CENTRIST_PYTHON: the `centrist` Python module (tools/python, pybind11).
# On by default when the Python headers and pybind11 are found; off by
# default in sanitizer and fuzz builds, where an instrumented extension would
# need the sanitizer runtime preloaded into the interpreter.
#
# The interpreter: /usr/bin/python3 when it exists and none is given
# (-DPython3_EXECUTABLE=...). Debian ships numpy, scikit-learn and pytest for
# it as packages; a python3 earlier on PATH (pyenv, a venv) usually has none.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the centrist module is built for")
endif()

set(centrist_python_default OFF)
if(NOT CENTRIST_SANITIZE AND NOT CENTRIST_FUZZ)
  find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(centrist_python_default ON)
  else()
    message(STATUS "Python module not built: needs the Python headers and pybind11 (apt-get install python3-dev pybind11-dev)")
  endif()
endif()
option(CENTRIST_PYTHON "Build the centrist Python module (pybind11)" ${centrist_python_default})

if(CENTRIST_PYTHON)
  find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  # Where `cmake --install` puts the package: the interpreter's platlib
  # (site-packages), relative to the install prefix when it lies under it, so
  # that `cmake --install build --prefix DIR` stays inside DIR.
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE centrist_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
  cmake_path(IS_PREFIX CMAKE_INSTALL_PREFIX "${centrist_platlib}" NORMALIZE centrist_platlib_under_prefix)
  if(centrist_platlib_under_prefix)
    cmake_path(RELATIVE_PATH centrist_platlib BASE_DIRECTORY "${CMAKE_INSTALL_PREFIX}")
  endif()
  set(CENTRIST_PYTHON_INSTALL_DIR "${centrist_platlib}" CACHE STRING
      "Where the centrist Python package is installed (relative: to the install prefix)")
  message(STATUS "Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), installed into ${CENTRIST_PYTHON_INSTALL_DIR}")
endif()
