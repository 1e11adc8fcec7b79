// Peak resident memory of the process, for `centrist bench`: the kernel's
// high-water mark (VmHWM in /proc/self/status) and its reset (writing "5" to
// /proc/self/clear_refs, Linux >= 4.0), so that each measured stage gets a
// peak of its own.
//
//   const bool reset = reset_peak_memory();        // false: the mark keeps the process-wide peak
//   run_stage();
//   std::optional<std::size_t> peak = peak_memory_bytes();
//
// Cost: one small /proc read or write (a few microseconds); the reset also
// trims the heap (up to a few milliseconds, outside any timed run). Outside Linux,
// or when /proc is not mounted, every function reports "unknown".
#pragma once

#include <cstddef>
#include <optional>

namespace centrist::core {

/// Returns freed heap memory to the system (glibc malloc_trim), then resets
/// the high-water mark to the current resident size.
/// @return false when the kernel refused or /proc is not available.
bool reset_peak_memory() noexcept;

/// The resident-size high-water mark (VmHWM), in bytes; nullopt when unknown.
std::optional<std::size_t> peak_memory_bytes() noexcept;

/// The current resident size (VmRSS), in bytes; nullopt when unknown.
std::optional<std::size_t> current_memory_bytes() noexcept;

}  // namespace centrist::core
