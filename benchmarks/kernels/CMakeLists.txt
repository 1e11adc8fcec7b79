# Google Benchmark micro-benchmarks of kernels/ (HIK rows, Gram matrices,
# fast HIK sums), with BigO fits.
centrist_add_benchmark(bench_kernels bench_kernels.cpp LIBS centrist::kernels centrist_synthetic_data)
