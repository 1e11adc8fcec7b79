#include "core/peak_memory.hpp"

#include <cstdio>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace centrist::core {
namespace {

// The value of a "Key:   1234 kB" line of /proc/self/status, in bytes.
std::optional<std::size_t> status_field(const char* key) noexcept {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return std::nullopt;
  std::optional<std::size_t> result;
  char line[256];
  const std::size_t key_length = std::strlen(key);
  while (std::fgets(line, sizeof line, f)) {
    if (std::strncmp(line, key, key_length) != 0 || line[key_length] != ':') continue;
    unsigned long long kb = 0;
    if (std::sscanf(line + key_length + 1, "%llu", &kb) == 1) result = static_cast<std::size_t>(kb) * 1024;
    break;
  }
  std::fclose(f);
  return result;
}

}  // namespace

bool reset_peak_memory() noexcept {
#if defined(__GLIBC__)
  // Hand freed heap pages back first: otherwise the previous run's freed
  // buffers stay resident and the next run reuses them without raising the
  // resident size, so its peak would not show its own working set.
  malloc_trim(0);
#endif
  std::FILE* f = std::fopen("/proc/self/clear_refs", "w");
  if (!f) return false;
  const bool written = std::fputs("5", f) >= 0;
  // The write reaches the kernel on close; a refusal shows up there.
  const bool closed = std::fclose(f) == 0;
  return written && closed;
}

std::optional<std::size_t> peak_memory_bytes() noexcept { return status_field("VmHWM"); }

std::optional<std::size_t> current_memory_bytes() noexcept { return status_field("VmRSS"); }

}  // namespace centrist::core
