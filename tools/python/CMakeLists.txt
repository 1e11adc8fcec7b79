# The `centrist` Python package: the extension centrist._centrist (pybind11
# over centrist::pipeline and the libraries below it) and the pure-Python
# files, laid out in the build tree as installed, so that
#   PYTHONPATH=build/tools/python /usr/bin/python3 -c 'import centrist'
# works without installing.
set(centrist_python_package ${CMAKE_CURRENT_BINARY_DIR}/centrist)

# NO_EXTRAS: no LTO (the libraries are not LTO-built; it would only slow the
# link) and no stripping.
pybind11_add_module(centrist_python MODULE NO_EXTRAS
  module.cpp
  bind_codebook.cpp
  bind_core.cpp
  bind_model.cpp
  bind_pact.cpp
  bind_train.cpp
  errors.cpp
  image_batch.cpp
  interrupt_progress.cpp
  numpy_image.cpp
  # The CLI's flag -> TrainParams mapping (and the --image-size check it
  # uses), shared so that options mean the same.
  ${PROJECT_SOURCE_DIR}/tools/cli_common.cpp
  ${PROJECT_SOURCE_DIR}/tools/pipeline_options.cpp
)
set_target_properties(centrist_python PROPERTIES
  OUTPUT_NAME _centrist
  LIBRARY_OUTPUT_DIRECTORY ${centrist_python_package})
target_link_libraries(centrist_python PRIVATE centrist::pipeline TBB::tbb)
target_compile_definitions(centrist_python PRIVATE CENTRIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # cli_common.cpp
centrist_target_defaults(centrist_python)

set(centrist_python_sources centrist/__init__.py centrist/sklearn.py)
foreach(file ${centrist_python_sources})
  configure_file(${file} ${CMAKE_CURRENT_BINARY_DIR}/${file} COPYONLY)
endforeach()

install(TARGETS centrist_python LIBRARY DESTINATION ${CENTRIST_PYTHON_INSTALL_DIR}/centrist COMPONENT python)
install(FILES ${centrist_python_sources} DESTINATION ${CENTRIST_PYTHON_INSTALL_DIR}/centrist COMPONENT python)
