// Native vector types for the per-level kernel sources (core/isa.hpp,
// cmake/CentristIsa.cmake): each such source is compiled once per
// instruction-set level, and this header gives it the vector width and
// register count of the level it is being compiled for.
//
//   level    vector bytes   float lanes   vector registers
//   sse4         16              4              16 xmm
//   avx2         32              8              16 ymm
//   avx512       64             16              32 zmm
//   generic      16              4              (the compiler's choice)
//
// Kernels block their accumulators by kRegisters so that they stay in
// registers on every level (a block that needs more spills to the stack on
// every iteration).
//
// Everything here sits in a namespace named after the level
// (CENTRIST_ISA_NAME), and so must everything else a per-level source
// defines: an inline function or template instantiation shared by name
// between two levels would be merged by the linker, and one level's
// instructions could end up running on a CPU without them.
//
//   using namespace centrist::simd;
//   VF acc = {};                                  // kFloatLanes floats
//   acc += 2.0f * load<VF>(row);
//   store(out, acc);
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "core/isa.hpp"

#ifndef CENTRIST_ISA_NAME
#error "core/simd.hpp is for the per-level kernel sources (compiled by centrist_isa_objects)"
#endif

namespace centrist::simd {
inline namespace CENTRIST_ISA_NAME {

#if defined(__AVX512F__)
inline constexpr int kVectorBytes = 64;
inline constexpr int kRegisters = 32;
#elif defined(__AVX2__)
inline constexpr int kVectorBytes = 32;
inline constexpr int kRegisters = 16;
#else
inline constexpr int kVectorBytes = 16;
inline constexpr int kRegisters = 16;
#endif

typedef float VF __attribute__((vector_size(kVectorBytes)));
typedef double VD __attribute__((vector_size(kVectorBytes)));
typedef std::uint32_t VU __attribute__((vector_size(kVectorBytes)));
typedef std::int32_t VI __attribute__((vector_size(kVectorBytes)));
typedef std::int64_t VL __attribute__((vector_size(kVectorBytes)));
typedef std::uint16_t VU16 __attribute__((vector_size(kVectorBytes)));
typedef std::uint8_t VU8 __attribute__((vector_size(kVectorBytes)));
// Half-width vectors, for conversions that double the element size.
typedef float HF __attribute__((vector_size(kVectorBytes / 2)));
typedef std::int32_t HI __attribute__((vector_size(kVectorBytes / 2)));
typedef std::uint32_t HU __attribute__((vector_size(kVectorBytes / 2)));
typedef std::uint16_t HU16 __attribute__((vector_size(kVectorBytes / 2)));

inline constexpr int kFloatLanes = kVectorBytes / 4;
inline constexpr int kDoubleLanes = kVectorBytes / 8;

/// Unaligned load of a whole vector from p.
template <class V, class T>
[[gnu::always_inline]] inline V load(const T* p) noexcept {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

/// Unaligned store of a whole vector to p.
template <class V, class T>
[[gnu::always_inline]] inline void store(T* p, const V& v) noexcept {
  std::memcpy(p, &v, sizeof v);
}

/// Every lane = x: x - 0 is x for every value (-0.0 too), and compilers
/// emit one broadcast for it (a per-lane loop or V{} + x emit more).
template <class V, class T>
[[gnu::always_inline]] inline V splat(T x) noexcept {
  return x - V{};
}

/// The dispatch table of this level (core/isa_kernels.hpp,
/// kernels/isa_kernels.hpp), built on first use by the `parts` that fill it
/// in: safe from other static initialisers that call kernels.
template <class Table, std::size_t N>
const Table& level_table(void (*const (&parts)[N])(Table&) noexcept) noexcept {
  static const Table table = [&] {
    Table t{};
    t.level = core::IsaLevel::CENTRIST_ISA_NAME;
    for (const auto part : parts) part(t);
    return t;
  }();
  return table;
}

/// Lane-wise minimum (exact for every type).
template <class V>
[[gnu::always_inline]] inline V vmin(const V& a, const V& b) noexcept {
  return b < a ? b : a;
}

}  // namespace CENTRIST_ISA_NAME
}  // namespace centrist::simd
