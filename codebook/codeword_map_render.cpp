#include "codebook/codeword_map_render.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "codebook/codeword_map.hpp"
#include "core/random.hpp"

namespace centrist::codebook {
namespace {

// Fixed root of the colour streams: changing it recolours every map.
constexpr std::uint64_t kColourSeed = 0x43454E5452495354ULL;  // "CENTRIST"

cv::Vec3b hsv_to_bgr(double h, double s, double v) {
  // h in [0, 6), s and v in [0, 1]: the textbook sector formula, so that
  // colours do not depend on OpenCV's rounding.
  const int sector = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = 0, g = 0, b = 0;
  switch (sector) {
    case 0: r = v, g = t, b = p; break;
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    default: r = v, g = p, b = q; break;
  }
  auto byte = [](double c) { return static_cast<unsigned char>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0)); };
  return {byte(b), byte(g), byte(r)};
}

}  // namespace

cv::Vec3b codeword_colour(int k) {
  if (k < 0) throw std::invalid_argument("codeword_colour: negative codeword " + std::to_string(k));
  core::Rng rng(core::derive_seed(kColourSeed, static_cast<std::uint64_t>(k)));
  const double h = rng.uniform() * 6.0;
  const double s = 0.55 + 0.45 * rng.uniform();
  const double v = 0.6 + 0.4 * rng.uniform();
  return hsv_to_bgr(h, s, v);
}

cv::Vec3b outside_colour() { return {128, 128, 128}; }
cv::Vec3b excluded_colour() { return {48, 48, 48}; }

cv::Mat3b render_codeword_map(const cv::Mat1i& words) {
  cv::Mat3b out(words.size());
  std::vector<cv::Vec3b> palette;
  for (int y = 0; y < words.rows; ++y) {
    const int* in = words.ptr<int>(y);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < words.cols; ++x) {
      const int w = in[x];
      if (w == kMapOutside) {
        o[x] = outside_colour();
      } else if (w < 0) {
        o[x] = excluded_colour();
      } else {
        if (static_cast<std::size_t>(w) >= palette.size()) {
          for (int k = static_cast<int>(palette.size()); k <= w; ++k) palette.push_back(codeword_colour(k));
        }
        o[x] = palette[static_cast<std::size_t>(w)];
      }
    }
  }
  return out;
}

std::vector<CodewordShare> most_frequent_codewords(const cv::Mat1i& words, int K, std::size_t top) {
  if (K <= 0) throw std::invalid_argument("most_frequent_codewords: K must be positive");
  std::vector<std::size_t> counts(static_cast<std::size_t>(K), 0);
  std::size_t total = 0;
  for (int y = 0; y < words.rows; ++y) {
    const int* in = words.ptr<int>(y);
    for (int x = 0; x < words.cols; ++x) {
      if (in[x] < 0) continue;
      if (in[x] >= K) {
        throw std::invalid_argument("most_frequent_codewords: map value " + std::to_string(in[x]) +
                                    " is not a codeword of a " + std::to_string(K) + "-word codebook");
      }
      ++counts[static_cast<std::size_t>(in[x])];
      ++total;
    }
  }
  std::vector<CodewordShare> shares;
  for (int k = 0; k < K; ++k) {
    if (counts[static_cast<std::size_t>(k)] == 0) continue;
    const std::size_t c = counts[static_cast<std::size_t>(k)];
    shares.push_back({k, c, static_cast<double>(c) / static_cast<double>(total)});
  }
  std::stable_sort(shares.begin(), shares.end(),
                   [](const CodewordShare& a, const CodewordShare& b) { return a.pixels > b.pixels; });
  if (shares.size() > top) shares.resize(top);
  return shares;
}

}  // namespace centrist::codebook
