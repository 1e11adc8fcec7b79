#include "core/pact_levels.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/census_transform.hpp"
#include "core/spatial_pyramid.hpp"

namespace centrist::core {
namespace {

__extension__ using int128 = __int128;

// Exact 2x2 box sums of `src` (w x h values, row stride `stride`) into dst
// (w/2 x h/2, contiguous). T is the source value type.
template <typename T>
void sum_2x2(const T* src, std::size_t stride, int w, int h, std::uint32_t* dst) {
  const int ow = w / 2;
  for (int y = 0; y < h / 2; ++y) {
    const T* a = src + static_cast<std::size_t>(2 * y) * stride;
    const T* b = a + stride;
    std::uint32_t* out = dst + static_cast<std::size_t>(y) * ow;
    for (int x = 0; x < ow; ++x) {
      out[x] = static_cast<std::uint32_t>(a[2 * x]) + a[2 * x + 1] + b[2 * x] + b[2 * x + 1];
    }
  }
}

// Raw per-block results of one channel, before normalisation.
struct RawBlocks {
  std::vector<std::uint32_t> histograms;  // blocks x 256
  std::vector<std::uint64_t> sum, sum_sq, pixels;
  void resize(int blocks) {
    histograms.assign(static_cast<std::size_t>(blocks) * kCentristBins, 0);
    sum.assign(static_cast<std::size_t>(blocks), 0);
    sum_sq.assign(static_cast<std::size_t>(blocks), 0);
    pixels.assign(static_cast<std::size_t>(blocks), 0);
  }
};

// Blocks of one level image into raw.*[first ...]: half-block cells first
// (each CT pixel counted once), then each block as the sum of its 2 x 2 cells.
void level_blocks(const cv::Mat1b& image, int level, cv::Size block, int first, RawBlocks& raw,
                  std::vector<std::uint32_t>& cells, std::vector<std::uint64_t>& cell_sum,
                  std::vector<std::uint64_t>& cell_sq) {
  const int n = 1 << level;   // regular blocks per side
  const int m = 2 * n;        // cells per side
  const int w = image.cols, h = image.rows;
  // Half-block boundaries floor(k * bw / 2), the same as pyramid_blocks on a
  // (n bw) x (n bh) image: floor(k * n * bw / 2^(l+1)).
  std::vector<int> bx(static_cast<std::size_t>(m) + 1), by(static_cast<std::size_t>(m) + 1);
  for (int k = 0; k <= m; ++k) {
    bx[static_cast<std::size_t>(k)] = k * block.width / 2;
    by[static_cast<std::size_t>(k)] = k * block.height / 2;
  }
  const std::size_t n_cells = static_cast<std::size_t>(m) * m;
  cells.assign(n_cells * kCentristBins, 0);
  cell_sum.assign(n_cells, 0);
  cell_sq.assign(n_cells, 0);

  const cv::Mat1b ct = census_transform(image);
  for (int cy = 0; cy < m; ++cy) {
    std::uint32_t* row_cells = cells.data() + static_cast<std::size_t>(cy) * m * kCentristBins;
    // CT values exist for image rows 1..h-2 and columns 1..w-2.
    const int y0 = std::max(by[static_cast<std::size_t>(cy)], kCensusBorder);
    const int y1 = std::min(by[static_cast<std::size_t>(cy) + 1], h - kCensusBorder);
    for (int y = y0; y < y1; ++y) {
      const std::uint8_t* line = ct.ptr(y - kCensusBorder) - kCensusBorder;  // indexed by image x
      for (int cx = 0; cx < m; ++cx) {
        std::uint32_t* hist = row_cells + static_cast<std::size_t>(cx) * kCentristBins;
        const int x0 = std::max(bx[static_cast<std::size_t>(cx)], kCensusBorder);
        const int x1 = std::min(bx[static_cast<std::size_t>(cx) + 1], w - kCensusBorder);
        for (int x = x0; x < x1; ++x) ++hist[line[x]];
      }
    }
    // Pixel sums use every pixel of the cell.
    for (int y = by[static_cast<std::size_t>(cy)]; y < by[static_cast<std::size_t>(cy) + 1]; ++y) {
      const std::uint8_t* line = image.ptr(y);
      for (int cx = 0; cx < m; ++cx) {
        std::uint32_t s = 0, q = 0;  // a cell row has at most bw/2+1 pixels: no overflow below 2^16 px
        for (int x = bx[static_cast<std::size_t>(cx)]; x < bx[static_cast<std::size_t>(cx) + 1]; ++x) {
          s += line[x];
          q += static_cast<std::uint32_t>(line[x]) * line[x];
        }
        cell_sum[static_cast<std::size_t>(cy) * m + cx] += s;
        cell_sq[static_cast<std::size_t>(cy) * m + cx] += q;
      }
    }
  }

  int b = first;
  for (int shifted = 0; shifted <= 1; ++shifted) {
    const int count = n - shifted;
    for (int r = 0; r < count; ++r) {
      for (int c = 0; c < count; ++c, ++b) {
        std::uint32_t* out = raw.histograms.data() + static_cast<std::size_t>(b) * kCentristBins;
        for (int dy = 0; dy < 2; ++dy) {
          for (int dx = 0; dx < 2; ++dx) {
            const std::size_t cell = static_cast<std::size_t>(2 * r + shifted + dy) * m + (2 * c + shifted + dx);
            const std::uint32_t* in = cells.data() + cell * kCentristBins;
            for (int k = 0; k < kCentristBins; ++k) out[k] += in[k];
            raw.sum[static_cast<std::size_t>(b)] += cell_sum[cell];
            raw.sum_sq[static_cast<std::size_t>(b)] += cell_sq[cell];
          }
        }
        raw.pixels[static_cast<std::size_t>(b)] = static_cast<std::uint64_t>(block.width) * block.height;
      }
    }
  }
}

// All blocks of all levels of one image.
void raw_blocks(const cv::Mat1b& gray, int levels, RawBlocks& raw) {
  const std::vector<cv::Mat1b> images = pact_level_images(gray, levels);
  const PactGeometry g = pact_geometry(gray.size(), levels);
  raw.resize(pyramid_block_count(levels));
  std::vector<std::uint32_t> cells;
  std::vector<std::uint64_t> cell_sum, cell_sq;
  for (int l = 0; l <= levels; ++l) {
    const int first = l == 0 ? 0 : pyramid_block_count(l - 1);
    level_blocks(images[static_cast<std::size_t>(l)], l, g.block, first, raw, cells, cell_sum, cell_sq);
  }
}

}  // namespace

PactGeometry pact_geometry(cv::Size image, int levels) {
  if (levels < 0 || levels > 6) {
    throw std::invalid_argument("pact_geometry: levels must be in [0, 6], got " + std::to_string(levels));
  }
  PactGeometry g;
  g.levels = levels;
  g.block = cv::Size(image.width >> levels, image.height >> levels);
  if (image.width <= 0 || image.height <= 0 || g.block.width < kPactMinBlockSide ||
      g.block.height < kPactMinBlockSide) {
    throw std::invalid_argument("pact_geometry: image " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " is too small for a level-" +
                                std::to_string(levels) + " pyramid (both sides must be at least " +
                                std::to_string(pact_min_image_side(levels)) + ")");
  }
  const cv::Size top = g.level_size(levels);
  g.crop = cv::Rect((image.width - top.width) / 2, (image.height - top.height) / 2, top.width, top.height);
  return g;
}

int pact_min_image_side(int levels) { return kPactMinBlockSide << levels; }

std::vector<cv::Mat1b> pact_level_images(const cv::Mat1b& gray, int levels) {
  if (gray.empty()) throw std::invalid_argument("pact_level_images: empty image");
  const PactGeometry g = pact_geometry(gray.size(), levels);
  std::vector<cv::Mat1b> images(static_cast<std::size_t>(levels) + 1);
  images[static_cast<std::size_t>(levels)] = gray(g.crop);
  // Exact box sums, level by level (each from the one above), then each
  // level's pixels = round-half-up(sum / 4^(L-l)).
  std::vector<std::uint32_t> sums, next;
  for (int l = levels - 1; l >= 0; --l) {
    const cv::Size above = g.level_size(l + 1);
    const cv::Size size = g.level_size(l);
    next.resize(static_cast<std::size_t>(size.area()));
    if (l == levels - 1) {
      const cv::Mat1b& top = images[static_cast<std::size_t>(levels)];
      sum_2x2(top.ptr(0), top.step1(), above.width, above.height, next.data());
    } else {
      sum_2x2(sums.data(), static_cast<std::size_t>(above.width), above.width, above.height, next.data());
    }
    sums.swap(next);
    const int shift = 2 * (levels - l);
    const std::uint32_t half = 1u << (shift - 1);
    cv::Mat1b image(size);
    for (int y = 0; y < size.height; ++y) {
      const std::uint32_t* in = sums.data() + static_cast<std::size_t>(y) * size.width;
      std::uint8_t* out = image.ptr(y);
      for (int x = 0; x < size.width; ++x) out[x] = static_cast<std::uint8_t>((in[x] + half) >> shift);
    }
    images[static_cast<std::size_t>(l)] = image;
  }
  return images;
}

bool pact_normalise(const std::uint32_t* h, float* out) {
  // Integer sums: the numerator of the variance is exact.
  std::int64_t s = 0, q = 0;
  for (int b = 1; b <= kPactBins; ++b) {
    s += h[b];
    q += static_cast<std::int64_t>(h[b]) * h[b];
  }
  const int128 numerator = static_cast<int128>(q) * kPactBins - static_cast<int128>(s) * s;
  if (numerator <= 0) {
    std::fill(out, out + kPactBins, 0.0f);
    return false;
  }
  const double mean = static_cast<double>(s) / kPactBins;
  const double inv_norm = 1.0 / std::sqrt(static_cast<double>(numerator) / kPactBins);
  for (int b = 1; b <= kPactBins; ++b) out[b - 1] = static_cast<float>((h[b] - mean) * inv_norm);
  return true;
}

void pact_blocks(const cv::Mat1b& gray, int levels, PactBlocks& out) {
  RawBlocks raw;
  raw_blocks(gray, levels, raw);
  const int count = pyramid_block_count(levels);
  out.count = count;
  out.centrist.resize(static_cast<std::size_t>(count) * kPactBins);
  out.mean.resize(static_cast<std::size_t>(count));
  out.stddev.resize(static_cast<std::size_t>(count));
  for (int b = 0; b < count; ++b) {
    const std::size_t i = static_cast<std::size_t>(b);
    pact_normalise(raw.histograms.data() + i * kCentristBins, out.centrist.data() + i * kPactBins);
    const auto n = static_cast<int128>(raw.pixels[i]);
    const int128 var_numerator = n * raw.sum_sq[i] - static_cast<int128>(raw.sum[i]) * raw.sum[i];
    const double pixels = static_cast<double>(raw.pixels[i]);
    out.mean[i] = static_cast<float>(static_cast<double>(raw.sum[i]) / pixels / 255.0);
    out.stddev[i] = static_cast<float>(std::sqrt(static_cast<double>(var_numerator)) / pixels / 255.0);
  }
}

PactBlocks pact_blocks(const cv::Mat1b& gray, int levels) {
  PactBlocks out;
  pact_blocks(gray, levels, out);
  return out;
}

std::vector<Histogram256> pact_block_histograms(const cv::Mat1b& gray, int levels) {
  RawBlocks raw;
  raw_blocks(gray, levels, raw);
  std::vector<Histogram256> out(raw.pixels.size());
  for (std::size_t b = 0; b < out.size(); ++b) {
    std::copy_n(raw.histograms.data() + b * kCentristBins, kCentristBins, out[b].begin());
  }
  return out;
}

}  // namespace centrist::core
