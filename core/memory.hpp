// Memory the process can still allocate, and a check to call before a large
// allocation (an n x n kernel matrix) so that a request that cannot fit is a
// clear ResourceError instead of an out-of-memory kill.
//
//   core::require_memory("HIK kernel matrix", n, n, sizeof(float));
//
// The estimate is the least of: MemAvailable in /proc/meminfo; the soft
// RLIMIT_AS minus the current virtual size (VmSize in /proc/self/status); the
// cgroup v2 limit memory.max minus memory.current of this process's cgroup.
// Cost: reads three small /proc or /sys files (~tens of microseconds); call it
// once per large allocation, not per row.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

namespace centrist::core {

/// "No limit known" (no /proc, no rlimit, no cgroup limit).
inline constexpr std::uint64_t kUnknownMemory = std::numeric_limits<std::uint64_t>::max();

/// Bytes this process can still allocate (see the file comment), or
/// kUnknownMemory when no source gives a bound.
std::uint64_t available_memory_bytes();

/// rows x cols x element_size, saturating at kUnknownMemory instead of
/// overflowing.
std::uint64_t matrix_bytes(std::uint64_t rows, std::uint64_t cols, std::uint64_t element_size) noexcept;

/// Throws ResourceError when a rows x cols matrix of element_size-byte
/// entries needs more than `available` bytes. The message names `what`, the
/// size, the bytes needed and the bytes available, and how to get by.
/// @param available defaults to available_memory_bytes() (injectable for tests).
void require_memory(std::string_view what, std::uint64_t rows, std::uint64_t cols, std::uint64_t element_size,
                    std::uint64_t available = available_memory_bytes());

/// What the machine gives this process at most: the least of physical RAM
/// (MemTotal), the soft RLIMIT_AS and the cgroup v2 memory.max; kUnknownMemory
/// when none is known. Unlike available_memory_bytes(), it does not move with
/// other processes, so a default derived from it is reproducible.
std::uint64_t machine_memory_bytes();

/// The default --memory-limit: kDefaultMemoryShare of machine_memory_bytes()
/// (3/4, leaving room for the page cache and the rest of the machine).
inline constexpr double kDefaultMemoryShare = 0.75;
std::uint64_t default_memory_limit();

/// A --memory-limit value: bytes with an optional binary suffix
/// ("6G", "1500M", "512MiB", "2g", "4096"; K, M, G, T are powers of 1024)
/// or a percentage of machine_memory_bytes() ("50%").
/// @throws std::invalid_argument naming the text when it is not a size, or is 0.
std::uint64_t parse_memory_size(std::string_view text);

/// Human-readable byte count ("1.50 GiB", "512 B").
std::string format_bytes(std::uint64_t bytes);

}  // namespace centrist::core
