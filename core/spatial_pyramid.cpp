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

// The regular block index along one axis that contains coordinate v, and the
// shifted one (or -1).
void axis_blocks(int v, int level, int side, int& regular, int& shifted) {
  const int n = 1 << level;
  regular = -1;
  shifted = -1;
  // n is at most 64: a linear scan over boundaries is cheap and exact.
  for (int i = 0; i < n; ++i) {
    if (v >= boundary(2 * i, level, side) && v < boundary(2 * i + 2, level, side)) regular = i;
    if (i + 1 < n && v >= boundary(2 * i + 1, level, side) && v < boundary(2 * i + 3, level, side)) shifted = i;
  }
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

PyramidIndex::PyramidIndex(int max_level, int width, int height)
    : max_level_(max_level), width_(width), height_(height), block_count_(0) {
  check(max_level, width, height);
  block_count_ = pyramid_block_count(max_level);
}

void PyramidIndex::append_blocks_containing(cv::Point p, std::vector<int>& out) const {
  if (p.x < 0 || p.y < 0 || p.x >= width_ || p.y >= height_) return;
  for (int level = 0; level <= max_level_; ++level) {
    const int n = 1 << level;
    int rx, sx, ry, sy;
    axis_blocks(p.x, level, width_, rx, sx);
    axis_blocks(p.y, level, height_, ry, sy);
    const int offset = level_offset(level);
    out.push_back(offset + ry * n + rx);
    if (sx >= 0 && sy >= 0) out.push_back(offset + n * n + sy * (n - 1) + sx);
  }
}

std::vector<int> PyramidIndex::blocks_containing(cv::Point p) const {
  std::vector<int> out;
  append_blocks_containing(p, out);
  return out;
}

}  // namespace centrist::core
