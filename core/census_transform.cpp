#include "core/census_transform.hpp"

#include <cstdint>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/simd.hpp"

namespace centrist::core {
namespace {

// 0xFF when a >= b, else 0: a byte-wide mask, so that the whole row is
// computed in 8-bit lanes (written with ints, as `(c >= u) << 7`, GCC widens
// every compare to 32-bit lanes and runs 4 times slower).
inline std::uint8_t ge_mask(std::uint8_t a, std::uint8_t b) {
  return static_cast<std::uint8_t>(a >= b ? 0xFF : 0x00);
}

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

// One output row of n pixels in blocks of 64; the last block overlaps the
// previous one instead of falling back to a scalar tail (each output pixel
// only depends on the input, so computing some twice is harmless).
CENTRIST_MULTIVERSION
void census_row(const std::uint8_t* up, const std::uint8_t* mid, const std::uint8_t* down, std::uint8_t* out,
                int n) {
  constexpr int kBlock = 64, kSmall = 16;
  if (n >= kBlock) {
    for (int x = 0;; x += kBlock) {
      if (x > n - kBlock) x = n - kBlock;
      census_span<kBlock>(up + x, mid + x, down + x, out + x);
      if (x == n - kBlock) break;
    }
  } else if (n >= kSmall) {
    for (int x = 0;; x += kSmall) {
      if (x > n - kSmall) x = n - kSmall;
      census_span<kSmall>(up + x, mid + x, down + x, out + x);
      if (x == n - kSmall) break;
    }
  } else {
    for (int x = 0; x < n; ++x) census_span<1>(up + x, mid + x, down + x, out + x);
  }
}

}  // namespace

cv::Mat1b census_transform(const cv::Mat1b& gray) {
  if (gray.rows < 3 || gray.cols < 3) {
    throw std::invalid_argument("census_transform: image must be at least 3x3, got " +
                                std::to_string(gray.cols) + "x" + std::to_string(gray.rows));
  }
  const int out_rows = gray.rows - 2;
  const int out_cols = gray.cols - 2;
  cv::Mat1b ct(out_rows, out_cols);
  auto rows = [&](int begin, int end) {
    for (int y = begin; y < end; ++y) census_row(gray.ptr(y), gray.ptr(y + 1), gray.ptr(y + 2), ct.ptr(y), out_cols);
  };
  // A 300x250 image takes a few microseconds: parallelism only pays for
  // large images, and then per band of rows (the output does not depend on it).
  if (static_cast<long>(out_rows) * out_cols < (1 << 20)) {
    rows(0, out_rows);
  } else {
    tbb::parallel_for(tbb::blocked_range<int>(0, out_rows, 64),
                      [&](const tbb::blocked_range<int>& r) { rows(r.begin(), r.end()); });
  }
  return ct;
}

unsigned char census_at(const cv::Mat1b& gray, int y, int x) {
  static constexpr int dy[8] = {-1, -1, -1, 0, 0, 1, 1, 1};
  static constexpr int dx[8] = {-1, 0, 1, -1, 1, -1, 0, 1};
  const unsigned char c = gray(y, x);
  unsigned value = 0;
  for (int k = 0; k < 8; ++k) {
    value = (value << 1) | (c >= gray(y + dy[k], x + dx[k]) ? 1u : 0u);
  }
  return static_cast<unsigned char>(value);
}

}  // namespace centrist::core
