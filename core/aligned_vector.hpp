// Vectors whose data starts on a cache line, for the tables that the vector
// kernels read row by row (rows of a multiple of 64 bytes):
//
//   core::AlignedVector<float> table(256 * kpad);   // a std::vector otherwise
//
// Why: at malloc's 16-byte alignment every zmm load of such a row straddles
// two cache lines (and every other ymm load), and a table's speed depended
// on where malloc happened to put it: bench_assign at K = 200 gave 1.6 or
// 2.2 M patches/s (AVX-512) from one process to the next. Only for these
// tables: aligning every array of the pipeline (LargeVector's small ones)
// raised the main job's peak resident memory by about 100 MB.
#pragma once

#include <cstddef>
#include <vector>

#include <boost/align/aligned_allocator.hpp>

namespace centrist::core {

inline constexpr std::size_t kCacheLineBytes = 64;

template <class T>
using AlignedVector = std::vector<T, boost::alignment::aligned_allocator<T, kCacheLineBytes>>;

}  // namespace centrist::core
