# Google Benchmark micro-benchmarks of kernels/ (HIK rows, Gram matrices,
# fast HIK sums), with BigO fits.
centrist_add_benchmark(bench_kernels bench_kernels.cpp LIBS centrist::kernels centrist_synthetic_data)
# The multiply-add ceiling of one core (the bound the assignment kernel is
# measured against); a plain program, AVX2 + FMA (+ AVX-512) by attribute.
centrist_add_benchmark(fma_peak fma_peak.cpp LIBS centrist::core)
