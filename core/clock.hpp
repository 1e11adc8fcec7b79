// Wall-clock helpers shared by the pipeline, the CLI and the benchmarks:
// elapsed seconds for per-stage timings and the UTC time stamp that model
// provenance records.
//
//   const auto t = std::chrono::steady_clock::now();
//   work();
//   stage_seconds["codebook"] = core::seconds_since(t);
#pragma once

#include <chrono>
#include <string>

namespace centrist::core {

/// Seconds elapsed on the steady clock since `start`.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The current UTC time as ISO 8601 ("2026-12-17T11:39:27Z").
std::string utc_timestamp();

}  // namespace centrist::core
