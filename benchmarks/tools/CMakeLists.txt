# Shared support of the comparison programs (the --json convention, timing,
# 15-scene sample) and the suite report (Markdown table + PNG chart).
add_library(centrist_bench_compare STATIC comparison.cpp)
add_library(centrist::bench_compare ALIAS centrist_bench_compare)
target_link_libraries(centrist_bench_compare PUBLIC centrist::core PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(centrist_bench_compare PRIVATE CENTRIST_SCENE15_DIR="${CENTRIST_BENCH_SCENE15_DIR}")
centrist_target_defaults(centrist_bench_compare)

add_executable(bench_report bench_report.cpp ratio_chart.cpp)
target_link_libraries(bench_report PRIVATE centrist::bench_compare opencv_imgproc opencv_imgcodecs)
centrist_target_defaults(bench_report)
