// Storage for large arrays that are written once and read often: model
// tables, support vectors, a model file's bytes. From 2 MiB up, the memory
// is mapped here, 2 MiB-aligned, with transparent huge pages requested
// (madvise; Linux), smaller arrays come from operator new.
//
//   core::LargeVector<std::uint32_t> table(n);   // a std::vector otherwise
//
// Why: loading a model touches its whole size in fresh memory, and each
// first touch of a 4 KiB page is a page fault. On the virtual machines this
// project runs on a fault costs about 9 us: a 24 MB bag-of-words model
// faulted 19 000 times, most of the 0.4 s of a one-image `centrist predict`
// (benchmarks/README.md, "Deploying a model"; bench_core's BM_FirstTouch:
// 64 MB in 139 ms, 5.3 ms with huge pages). A 2 MiB page faults once for
// 512 of them. Header-only, so that the maths libraries (kernels/) use it without
// linking core. Where the kernel has huge pages off ("never"), the request is
// ignored and the arrays behave as before.
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace centrist::core {

/// Allocations of this many bytes and more are mapped with huge pages requested.
inline constexpr std::size_t kLargePageBytes = std::size_t{2} << 20;

namespace detail {

inline std::size_t round_up_to_large_page(std::size_t bytes) {
  return (bytes + kLargePageBytes - 1) / kLargePageBytes * kLargePageBytes;
}

}  // namespace detail

/// Memory for `bytes` (2 MiB-aligned for large ones, the default new
/// alignment for small ones). @throws std::bad_alloc.
inline void* allocate_large(std::size_t bytes) {
#if defined(__linux__)
  if (bytes >= kLargePageBytes) {
    // Map one huge page more than needed and trim both ends, so that the
    // region starts on a 2 MiB boundary (huge pages are aligned ones).
    const std::size_t size = detail::round_up_to_large_page(bytes);
    void* raw = mmap(nullptr, size + kLargePageBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const auto start = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t aligned = (start + kLargePageBytes - 1) / kLargePageBytes * kLargePageBytes;
    if (aligned > start) munmap(raw, aligned - start);
    const std::uintptr_t tail = start + size + kLargePageBytes - (aligned + size);
    if (tail > 0) munmap(reinterpret_cast<void*>(aligned + size), tail);
    void* p = reinterpret_cast<void*>(aligned);
    madvise(p, size, MADV_HUGEPAGE);  // advice only: a kernel without THP keeps 4 KiB pages
    return p;
  }
#endif
  return ::operator new(bytes);
}

/// Frees what allocate_large(bytes) returned (the same `bytes`).
inline void deallocate_large(void* p, std::size_t bytes) noexcept {
  if (p == nullptr) return;
#if defined(__linux__)
  if (bytes >= kLargePageBytes) {
    munmap(p, detail::round_up_to_large_page(bytes));
    return;
  }
#endif
  ::operator delete(p);
}

template <class T>
struct LargePageAllocator {
  using value_type = T;
  static_assert(alignof(T) <= alignof(std::max_align_t), "LargePageAllocator: over-aligned types are not supported");

  LargePageAllocator() noexcept = default;
  template <class U>
  LargePageAllocator(const LargePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) { return static_cast<T*>(allocate_large(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { deallocate_large(p, n * sizeof(T)); }

  friend bool operator==(const LargePageAllocator&, const LargePageAllocator&) noexcept { return true; }
};

template <class T>
using LargeVector = std::vector<T, LargePageAllocator<T>>;

}  // namespace centrist::core
