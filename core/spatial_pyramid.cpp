#include "core/spatial_pyramid.hpp"

#include <stdexcept>
#include <string>

namespace centrist::core {
namespace {

void check(int max_level, int width, int height) {
  if (max_level < 0 || max_level > 6) {
    throw std::invalid_argument("spatial pyramid: level must be in [0, 6], got " + std::to_string(max_level));
  }
  const int cells = 1 << (max_level + 1);
  if (width < cells || height < cells) {
    throw std::invalid_argument("spatial pyramid: image " + std::to_string(width) + "x" + std::to_string(height) +
                                " too small for level " + std::to_string(max_level));
  }
}

// Half-block boundary k of level l along a side of `side` pixels.
int boundary(int k, int level, int side) { return static_cast<int>((static_cast<long long>(k) * side) >> (level + 1)); }

// Index of the first block of `level` in the pyramid order.
int level_offset(int level) {
  int offset = 0;
  for (int l = 0; l < level; ++l) {
    const int n = 1 << l;
    offset += n * n + (n - 1) * (n - 1);
  }
  return offset;
}

}  // namespace

int pyramid_block_count(int max_level) { return level_offset(max_level + 1); }

std::vector<PyramidBlock> pyramid_blocks(int max_level, int width, int height) {
  check(max_level, width, height);
  std::vector<PyramidBlock> blocks;
  blocks.reserve(pyramid_block_count(max_level));
  for (int level = 0; level <= max_level; ++level) {
    const int n = 1 << level;
    for (int shifted = 0; shifted <= 1; ++shifted) {
      const int m = n - shifted;
      for (int r = 0; r < m; ++r) {
        for (int c = 0; c < m; ++c) {
          const int x0 = boundary(2 * c + shifted, level, width);
          const int x1 = boundary(2 * c + shifted + 2, level, width);
          const int y0 = boundary(2 * r + shifted, level, height);
          const int y1 = boundary(2 * r + shifted + 2, level, height);
          blocks.push_back({level, shifted == 1, cv::Rect(x0, y0, x1 - x0, y1 - y0)});
        }
      }
    }
  }
  return blocks;
}

}  // namespace centrist::core
