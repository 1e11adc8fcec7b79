// Instruction-set levels of the hot loops and the one the program runs at.
//
// The libraries are built for x86-64-v2 (SSE4.2, POPCNT: any x86-64 machine
// of the last decade); their hot loops are also compiled for x86-64-v3
// (AVX2, FMA, BMI2) and x86-64-v4 (AVX-512 F/BW/CD/DQ/VL), each version in
// its own translation unit (CMake: centrist_isa_objects), and one level is
// chosen once, at the first use:
//  - the best level the CPU supports (and this build compiled), or
//  - the level named by the environment variable CENTRIST_ISA
//    (sse4 | avx2 | avx512), read once. A level above what the CPU supports,
//    or an unknown name, is not an error: the level is clamped to the CPU's
//    (or the CPU's best is used) and isa_selection().warning says so, which
//    the `centrist` program prints on stderr. Forcing a lower level is how
//    every path is measured and tested on one machine.
// Other architectures (and builds with CENTRIST_NO_MULTIVERSION defined)
// have one level, `generic`: the plain C++ loops.
//
// Every level gives bit-identical results: the kernels keep integer sums
// exact and float reductions in a fixed order (tests/kernels compare the
// levels value for value).
//
//   core::IsaLevel l = core::isa_level();                 // e.g. IsaLevel::avx2
//   std::printf("%s on %s\n", core::to_string(l).data(), core::cpu_model_name().c_str());
//
// Cost: the selection reads cpuid and one environment variable, once.
// Header-only, so that kernels/ can use it without linking core.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace centrist::core {

/// Ordered: a higher level runs every instruction of the lower ones.
enum class IsaLevel { generic = 0, sse4 = 1, avx2 = 2, avx512 = 3 };

/// "generic", "sse4", "avx2", "avx512".
constexpr std::string_view to_string(IsaLevel level) noexcept {
  switch (level) {
    case IsaLevel::generic: return "generic";
    case IsaLevel::sse4: return "sse4";
    case IsaLevel::avx2: return "avx2";
    case IsaLevel::avx512: return "avx512";
  }
  return "generic";
}

/// The level named `name` (as to_string spells it), or nullopt.
constexpr std::optional<IsaLevel> isa_level_from_string(std::string_view name) noexcept {
  for (IsaLevel l : {IsaLevel::generic, IsaLevel::sse4, IsaLevel::avx2, IsaLevel::avx512})
    if (name == to_string(l)) return l;
  return std::nullopt;
}

/// True when the hot loops were compiled per x86 level in this build.
constexpr bool isa_levels_compiled() noexcept {
#if (defined(__x86_64__) || defined(_M_X64)) && !defined(CENTRIST_NO_MULTIVERSION)
  return true;
#else
  return false;
#endif
}

/// The lowest level of this build (what runs on every machine it targets).
constexpr IsaLevel lowest_isa_level() noexcept { return isa_levels_compiled() ? IsaLevel::sse4 : IsaLevel::generic; }

/// The best level this CPU supports among the levels compiled (cpuid,
/// including the operating system's support of the AVX / AVX-512 state).
inline IsaLevel cpu_isa_level() noexcept {
#if (defined(__x86_64__) || defined(_M_X64)) && !defined(CENTRIST_NO_MULTIVERSION) && defined(__GNUC__)
  __builtin_cpu_init();
  const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
                  __builtin_cpu_supports("bmi2");
  const bool v4 = v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                  __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                  __builtin_cpu_supports("avx512vl");
  return v4 ? IsaLevel::avx512 : v3 ? IsaLevel::avx2 : IsaLevel::sse4;
#else
  return IsaLevel::generic;
#endif
}

/// What was chosen, and why.
struct IsaSelection {
  IsaLevel level = IsaLevel::generic;  ///< the level the hot loops run at
  IsaLevel cpu = IsaLevel::generic;    ///< the best level the CPU supports (cpu_isa_level())
  std::string requested;               ///< CENTRIST_ISA as set ("" when unset)
  std::string warning;                 ///< why `requested` was not honoured ("" when it was)
};

/// The selection for a given CENTRIST_ISA value (null: unset) on a CPU
/// whose best level is `cpu` (what isa_selection() applies; exposed for tests).
inline IsaSelection select_isa_level(const char* requested, IsaLevel cpu) {
  IsaSelection s;
  s.cpu = cpu;
  s.level = cpu;
  if (requested == nullptr || *requested == '\0') return s;
  s.requested = requested;
  const std::optional<IsaLevel> want = isa_level_from_string(s.requested);
  if (!want) {
    s.warning = "CENTRIST_ISA=" + s.requested + " is not a level (sse4, avx2, avx512); running at " +
                std::string(to_string(cpu));
  } else if (*want > cpu) {
    s.warning = "CENTRIST_ISA=" + s.requested + " is above what this CPU supports; running at " +
                std::string(to_string(cpu));
  } else if (*want < lowest_isa_level()) {
    s.level = lowest_isa_level();
    s.warning = "CENTRIST_ISA=" + s.requested + " is below this build's lowest level; running at " +
                std::string(to_string(s.level));
  } else {
    s.level = *want;
  }
  return s;
}

/// The selection of this process, made once (thread-safe).
inline const IsaSelection& isa_selection() {
  static const IsaSelection selection = select_isa_level(std::getenv("CENTRIST_ISA"), cpu_isa_level());
  return selection;
}

/// The level the hot loops run at (isa_selection().level).
inline IsaLevel isa_level() { return isa_selection().level; }

/// True when `level` can run here: compiled in this build and supported by the CPU.
inline bool isa_level_runs(IsaLevel level) noexcept {
  return level >= lowest_isa_level() && level <= cpu_isa_level();
}

/// The CPU's "model name" from /proc/cpuinfo ("unknown CPU" elsewhere).
inline std::string cpu_model_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) break;
    const std::size_t start = line.find_first_not_of(" \t", colon + 1);
    return start == std::string::npos ? std::string("unknown CPU") : line.substr(start);
  }
  return "unknown CPU";
}

/// One line for reports: "avx2 (CPU: AMD EPYC, supports avx512; CENTRIST_ISA=avx2)".
inline std::string isa_description() {
  const IsaSelection& s = isa_selection();
  std::string text = std::string(to_string(s.level)) + " (CPU: " + cpu_model_name() + ", supports " +
                     std::string(to_string(s.cpu));
  if (!s.requested.empty()) text += "; CENTRIST_ISA=" + s.requested;
  return text + ")";
}

/// The dispatch table of `level` among `tables`, the accessors of the levels
/// compiled, lowest first (what CENTRIST_ISA_LEVEL_TABLES defines).
/// @throws std::invalid_argument when this machine cannot run `level`.
template <class Table, std::size_t N>
const Table& isa_table(const Table& (*const (&tables)[N])() noexcept, IsaLevel level) {
  if (!isa_level_runs(level))
    throw std::invalid_argument("isa level " + std::string(to_string(level)) + " cannot run here (this machine runs " +
                                std::string(to_string(lowest_isa_level())) + " to " +
                                std::string(to_string(cpu_isa_level())) + ")");
  const auto i = static_cast<std::size_t>(static_cast<int>(level) - static_cast<int>(lowest_isa_level()));
  return tables[i < N ? i : N - 1]();
}

}  // namespace centrist::core

// For a dispatch source (core/isa_kernels.cpp, kernels/isa_kernels.cpp):
// declares `const Type& level_kernels() noexcept` of every level compiled
// (each defined in that level's namespace by cmake/CentristIsa.cmake's
// objects) and defines kLevelTables, their accessors lowest level first.
#if (defined(__x86_64__) || defined(_M_X64)) && !defined(CENTRIST_NO_MULTIVERSION)
#define CENTRIST_ISA_LEVEL_TABLES(Type)                                               \
  namespace sse4 {                                                                   \
  const Type& level_kernels() noexcept;                                              \
  }                                                                                  \
  namespace avx2 {                                                                   \
  const Type& level_kernels() noexcept;                                              \
  }                                                                                  \
  namespace avx512 {                                                                 \
  const Type& level_kernels() noexcept;                                              \
  }                                                                                  \
  constexpr const Type& (*const kLevelTables[])() noexcept = {                       \
      &sse4::level_kernels, &avx2::level_kernels, &avx512::level_kernels}
#else
#define CENTRIST_ISA_LEVEL_TABLES(Type)                                                    \
  namespace generic {                                                                     \
  const Type& level_kernels() noexcept;                                                   \
  }                                                                                       \
  constexpr const Type& (*const kLevelTables[])() noexcept = {&generic::level_kernels}
#endif
