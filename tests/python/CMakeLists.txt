# The Python tests (pytest), one ctest per file so that they run in
# parallel, against the package in the build tree. Registered only when the
# interpreter has numpy, pytest and scikit-learn.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest, sklearn"
                RESULT_VARIABLE centrist_python_test_deps OUTPUT_QUIET ERROR_QUIET)
if(NOT centrist_python_test_deps EQUAL 0)
  message(STATUS "Python tests not registered: ${Python3_EXECUTABLE} lacks numpy, pytest or scikit-learn "
                 "(apt-get install python3-numpy python3-pytest python3-sklearn)")
  return()
endif()

foreach(name core encoders errors example install model sklearn sklearn_checks)
  add_test(NAME python_${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(python_${name} PROPERTIES TIMEOUT 900 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/tools/python;PYTHONDONTWRITEBYTECODE=1;CENTRIST_CLI=$<TARGET_FILE:centrist>;CENTRIST_EXAMPLES=${PROJECT_SOURCE_DIR}/examples/python;CENTRIST_SCENE15_DEFAULT=${CENTRIST_SCENE15_DIR};CENTRIST_BUILD_DIR=${PROJECT_BINARY_DIR};CENTRIST_CMAKE=${CMAKE_COMMAND};CENTRIST_PYTHON_INSTALL_DIR=${CENTRIST_PYTHON_INSTALL_DIR}")
endforeach()
