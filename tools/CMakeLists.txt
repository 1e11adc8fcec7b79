add_executable(centrist
  main.cpp
  cli_common.cpp
  cmd_describe.cpp
  draw_confusion.cpp
  terminal_progress.cpp
)
target_link_libraries(centrist PRIVATE centrist::core nlohmann_json::nlohmann_json)
target_compile_definitions(centrist PRIVATE CENTRIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
centrist_target_defaults(centrist)
install(TARGETS centrist RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_sources(centrist PRIVATE cmd_encode.cpp cmd_visualize.cpp draw_sheet.cpp)  # encode, visualize (helper C)
target_link_libraries(centrist PRIVATE centrist::codebook)  # encode, visualize (helper C)
target_sources(centrist PRIVATE cmd_codebook.cpp)  # codebook (helper B; links centrist::codebook above)
target_sources(centrist PRIVATE cmd_train.cpp cmd_predict.cpp cmd_model.cpp cmd_experiment.cpp pipeline_options.cpp)  # train, predict, model (lead)
target_link_libraries(centrist PRIVATE centrist::model)
target_sources(centrist PRIVATE cmd_bench.cpp bench_stages.cpp bench_report.cpp bench_chart.cpp peak_memory.cpp)  # bench (helper G)
