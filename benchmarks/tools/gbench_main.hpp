// main() of the Google Benchmark programs: BENCHMARK_MAIN() plus the CPU
// model and the instruction-set level our code runs at (core/isa.hpp) in the
// benchmark context, so that they appear in the console header and in
// --benchmark_out JSON ("context").
//
//   int main(int argc, char** argv) { return centrist::bench::gbench_main(argc, argv); }
#pragma once

#include <string>

#include <benchmark/benchmark.h>

#include "core/isa.hpp"

namespace centrist::bench {

inline int gbench_main(int argc, char** argv) {
  benchmark::AddCustomContext("cpu_model", core::cpu_model_name());
  benchmark::AddCustomContext("isa_level", std::string(core::to_string(core::isa_level())));
  benchmark::AddCustomContext("isa", core::isa_description());
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace centrist::bench
