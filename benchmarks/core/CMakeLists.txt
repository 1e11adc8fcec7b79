# Core benchmarks: Google Benchmark micro-benchmarks (bench_core) and the
# dense CENTRIST vs decode vs naive comparison (bench_describe_compare).
add_library(centrist_bench_images STATIC bench_images.cpp)
target_link_libraries(centrist_bench_images PUBLIC centrist::core centrist::bench_compare)
centrist_target_defaults(centrist_bench_images)

centrist_add_benchmark(bench_core bench_core.cpp LIBS centrist::core centrist_bench_images)
centrist_add_benchmark(bench_describe_compare bench_describe_compare.cpp LIBS centrist::core centrist::bench_compare)

# Spatial PACT extraction speed vs JPEG decode, 1 and 2 threads.
centrist_add_benchmark(bench_pact_compare bench_pact_compare.cpp LIBS centrist::core centrist::bench_compare)
