#include "core/memory.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "core/errors.hpp"

namespace centrist::core {
namespace {

// "<key>: <number> kB" line of a /proc file, in bytes.
std::uint64_t proc_kb_field(const char* file, const std::string& key) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.compare(0, key.size(), key) != 0 || line.size() <= key.size() || line[key.size()] != ':') continue;
    std::istringstream value(line.substr(key.size() + 1));
    std::uint64_t kb = 0;
    if (value >> kb) return kb * 1024;
  }
  return kUnknownMemory;
}

// The cgroup v2 folder of this process ("0::/path" in /proc/self/cgroup).
std::string cgroup_dir() {
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("0::", 0) == 0) return "/sys/fs/cgroup" + line.substr(3);
  }
  return {};
}

std::uint64_t read_number(const std::string& file) {
  std::ifstream in(file);
  std::string word;
  if (!(in >> word) || word == "max") return kUnknownMemory;
  try {
    return std::stoull(word);
  } catch (const std::exception&) {
    return kUnknownMemory;
  }
}

std::uint64_t cgroup_left() {
  const std::string dir = cgroup_dir();
  if (dir.empty()) return kUnknownMemory;
  const std::uint64_t limit = read_number(dir + "/memory.max");
  if (limit == kUnknownMemory) return kUnknownMemory;
  const std::uint64_t used = read_number(dir + "/memory.current");
  if (used == kUnknownMemory) return limit;
  return used >= limit ? 0 : limit - used;
}

std::uint64_t address_space_left() {
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return kUnknownMemory;
  const std::uint64_t used = proc_kb_field("/proc/self/status", "VmSize");
  if (used == kUnknownMemory) return static_cast<std::uint64_t>(limit.rlim_cur);
  return used >= limit.rlim_cur ? 0 : static_cast<std::uint64_t>(limit.rlim_cur) - used;
}

}  // namespace

std::uint64_t machine_memory_bytes() {
  rlimit limit{};
  const std::uint64_t rlimit_as = (::getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY)
                                      ? kUnknownMemory
                                      : static_cast<std::uint64_t>(limit.rlim_cur);
  const std::string dir = cgroup_dir();
  const std::uint64_t cgroup = dir.empty() ? kUnknownMemory : read_number(dir + "/memory.max");
  return std::min({proc_kb_field("/proc/meminfo", "MemTotal"), rlimit_as, cgroup});
}

std::uint64_t default_memory_limit() {
  const std::uint64_t machine = machine_memory_bytes();
  if (machine == kUnknownMemory) return kUnknownMemory;
  return static_cast<std::uint64_t>(static_cast<double>(machine) * kDefaultMemoryShare);
}

std::uint64_t parse_memory_size(std::string_view text) {
  const std::string s(text);
  auto bad = [&](const char* why) {
    return std::invalid_argument("memory size '" + s + "': " + why +
                                 " (examples: 6G, 1500M, 512MiB, 50% of the machine's memory)");
  };
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(s, &used);
  } catch (const std::exception&) {
    throw bad("not a number");
  }
  if (!(value > 0) || !std::isfinite(value)) throw bad("must be positive");
  std::string unit = s.substr(used);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (unit == "%") {
    const std::uint64_t machine = machine_memory_bytes();
    if (machine == kUnknownMemory) throw bad("a percentage needs the machine's memory, which is unknown here");
    if (value > 100) throw bad("more than 100%");
    return static_cast<std::uint64_t>(static_cast<double>(machine) * value / 100.0);
  }
  static const std::pair<const char*, int> units[] = {{"", 0},    {"B", 0},   {"K", 1},  {"KB", 1}, {"KIB", 1},
                                                      {"M", 2},   {"MB", 2},  {"MIB", 2}, {"G", 3},  {"GB", 3},
                                                      {"GIB", 3}, {"T", 4},   {"TB", 4}, {"TIB", 4}};
  for (const auto& [name, power] : units) {
    if (unit != name) continue;
    const double bytes = value * std::pow(1024.0, power);
    if (bytes >= 1.8e19) throw bad("too large");
    if (bytes < 1) throw bad("less than one byte");
    return static_cast<std::uint64_t>(bytes);
  }
  throw bad("unknown unit");
}

std::uint64_t available_memory_bytes() {
  return std::min({proc_kb_field("/proc/meminfo", "MemAvailable"), address_space_left(), cgroup_left()});
}

std::uint64_t matrix_bytes(std::uint64_t rows, std::uint64_t cols, std::uint64_t element_size) noexcept {
  std::uint64_t cells = 0;
  std::uint64_t bytes = 0;
  if (__builtin_mul_overflow(rows, cols, &cells) || __builtin_mul_overflow(cells, element_size, &bytes))
    return kUnknownMemory;
  return bytes;
}

std::string format_bytes(std::uint64_t bytes) {
  if (bytes == kUnknownMemory) return "unlimited";
  static const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1024.0 && u < 5) {
    v /= 1024.0;
    ++u;
  }
  char buf[48];
  if (u == 0)
    std::snprintf(buf, sizeof buf, "%llu B", static_cast<unsigned long long>(bytes));
  else
    std::snprintf(buf, sizeof buf, "%.2f %s", v, units[u]);
  return buf;
}

void require_memory(std::string_view what, std::uint64_t rows, std::uint64_t cols, std::uint64_t element_size,
                    std::uint64_t available) {
  const std::uint64_t needed = matrix_bytes(rows, cols, element_size);
  if (needed <= available) return;
  std::string message(what);
  message += ": a " + std::to_string(rows) + " x " + std::to_string(cols) + " matrix needs " + format_bytes(needed) +
             " (" + std::to_string(needed) + " bytes) but only " + format_bytes(available) + " (" +
             std::to_string(available) +
             " bytes) are available (MemAvailable, RLIMIT_AS, cgroup memory.max); use fewer training images or a "
             "smaller kernel cache";
  throw ResourceError(message, needed, available);
}

}  // namespace centrist::core
