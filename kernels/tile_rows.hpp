// The tiled, parallel sweep of every kernel matrix (dense and sparse): an
// m x n result computed in kTile x kTile tiles that stay in cache, tiles
// in parallel with TBB, one call per (row, tile column range).
#pragma once

#include <algorithm>
#include <cstddef>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace centrist::kernels::detail {

inline constexpr std::size_t kTile = 64;

/// Calls row(i, j0, j1) for every row i of an m x n result, over the columns
/// [j0, j1) of each tile; only j >= i when `upper` (a Gram matrix, a == b).
/// Each (i, column range) is visited once, so the result does not depend on
/// the thread count.
template <class Row>
void for_each_tile_row(std::size_t m, std::size_t n, bool upper, const Row& row) {
  const std::size_t ti = (m + kTile - 1) / kTile;
  const std::size_t tj = (n + kTile - 1) / kTile;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ti * tj, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t w = r.begin(); w < r.end(); ++w) {
      const std::size_t bi = w / tj;
      const std::size_t bj = w % tj;
      if (upper && bj < bi) continue;
      for (std::size_t i = bi * kTile; i < std::min(m, (bi + 1) * kTile); ++i) {
        const std::size_t j0 = upper ? std::max(i, bj * kTile) : bj * kTile;
        row(i, j0, std::min(n, (bj + 1) * kTile));
      }
    }
  });
}

}  // namespace centrist::kernels::detail
