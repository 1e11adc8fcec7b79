// The census transform of one row, for one level (core/isa_kernels.hpp).
//
// No standard-library templates here (core/simd.hpp says why).
#include <cstdint>

#include "core/isa_kernels.hpp"

namespace centrist::core::detail::CENTRIST_ISA_NAME {
namespace {

// 0xFF when a >= b, else 0: a byte-wide mask, so that the whole row is
// computed in 8-bit lanes (written with ints, as `(c >= u) << 7`, compilers
// widen every compare to 32-bit lanes and run 4 times slower).
inline std::uint8_t ge_mask(std::uint8_t a, std::uint8_t b) { return static_cast<std::uint8_t>(a >= b ? 0xFF : 0x00); }

// `n` output pixels: independent compares AND-ed with their bit and OR-ed
// together, branch-free. With a constant n the loop becomes straight vector
// code (one 64-byte vector with AVX-512, two with AVX2, four with SSE4).
template <int n>
inline void census_span(const std::uint8_t* __restrict up, const std::uint8_t* __restrict mid,
                        const std::uint8_t* __restrict down, std::uint8_t* __restrict out) {
  for (int x = 0; x < n; ++x) {
    const std::uint8_t c = mid[x + 1];
    out[x] = static_cast<std::uint8_t>(
        (ge_mask(c, up[x]) & 0x80) | (ge_mask(c, up[x + 1]) & 0x40) | (ge_mask(c, up[x + 2]) & 0x20) |
        (ge_mask(c, mid[x]) & 0x10) | (ge_mask(c, mid[x + 2]) & 0x08) | (ge_mask(c, down[x]) & 0x04) |
        (ge_mask(c, down[x + 1]) & 0x02) | (ge_mask(c, down[x + 2]) & 0x01));
  }
}

// Blocks of `block` pixels over n >= block pixels; the last block overlaps
// the previous one instead of a scalar tail (each output pixel only depends
// on the input, so computing some twice is harmless).
template <int block>
inline void census_blocks(const std::uint8_t* up, const std::uint8_t* mid, const std::uint8_t* down,
                          std::uint8_t* out, int n) {
  for (int x = 0;; x += block) {
    if (x > n - block) x = n - block;
    census_span<block>(up + x, mid + x, down + x, out + x);
    if (x == n - block) break;
  }
}

void census_row(const std::uint8_t* up, const std::uint8_t* mid, const std::uint8_t* down, std::uint8_t* out,
                int n) noexcept {
  if (n >= 64) {
    census_blocks<64>(up, mid, down, out, n);
  } else if (n >= 16) {
    census_blocks<16>(up, mid, down, out, n);
  } else {
    for (int x = 0; x < n; ++x) census_span<1>(up + x, mid + x, down + x, out + x);
  }
}

}  // namespace

void add_census_kernels(IsaKernels& t) noexcept { t.census_row = census_row; }

}  // namespace centrist::core::detail::CENTRIST_ISA_NAME
