# The `centrist` program: one thin file per command (parse the options, call
# the libraries, print), plus the drawing of reports and the terminal
# progress bar.
add_subdirectory(mpi)  # centrist::mpi, the program's place in an MPI job

add_executable(centrist
  main.cpp
  bench_chart.cpp
  bench_report.cpp
  cli_common.cpp
  cmd_bench.cpp
  cmd_codebook.cpp
  cmd_describe.cpp
  cmd_encode.cpp
  cmd_experiment.cpp
  experiment_report.cpp
  cmd_model.cpp
  cmd_predict.cpp
  cmd_train.cpp
  cmd_visualize.cpp
  draw_confusion.cpp
  draw_sheet.cpp
  pipeline_options.cpp
  terminal_progress.cpp
)
target_link_libraries(centrist PRIVATE centrist::pipeline centrist::mpi nlohmann_json::nlohmann_json)
target_compile_definitions(centrist PRIVATE CENTRIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
centrist_target_defaults(centrist)
install(TARGETS centrist RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(CENTRIST_PYTHON)
  add_subdirectory(python)  # the centrist Python module
endif()
