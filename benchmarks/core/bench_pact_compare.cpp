// bench_pact_compare: spatial PACT feature extraction speed on 15-scene
// JPEGs, beside JPEG decode of the same files:
//   - per image on one core (fastest of R rounds; decode, the block stage
//     core::pact_blocks alone, SpatialPact::describe, and describe with the
//     Sobel variant alternate within a round, so noise hits them alike),
//   - throughput of SpatialPact::describe_all over all the decoded images
//     with 1 and with 2 TBB threads (fastest of R runs),
//   - the PCA training time on the first images of each class.
// Target: at least 2000 images/s per core for L = 2 without Sobel, excluding
// decode (the paper reports about 50 frames/s on a 2 GHz Pentium 4,
// including a 1-NN match).
//
//   bench_pact_compare [--images N] [--reps R] [--json FILE]
//
// Images are taken round-robin over the classes (CENTRIST_SCENE15 or the
// CMake default path); without the dataset the program says so and exits 0.
// Output: Markdown tables, then the comparison rows of the suite convention
// (benchmarks/README.md).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <tbb/global_control.h>

#include "benchmarks/tools/comparison.hpp"
#include "core/file_bytes.hpp"
#include "core/image.hpp"
#include "core/pact_levels.hpp"
#include "core/spatial_pact.hpp"

namespace fs = std::filesystem;
using namespace centrist;

namespace {

struct Options {
  std::size_t images = 150;  // 10 per class
  int reps = 5;
};

Options parse(const std::vector<std::string>& rest) {
  Options o;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    auto value = [&]() -> long {
      if (i + 1 >= rest.size()) throw std::invalid_argument(rest[i] + " needs a value");
      const long v = std::stol(rest[++i]);
      if (v < 1) throw std::invalid_argument(rest[i - 1] + " must be >= 1");
      return v;
    };
    if (rest[i] == "--images") o.images = static_cast<std::size_t>(value());
    else if (rest[i] == "--reps") o.reps = static_cast<int>(value());
    else throw std::invalid_argument("unknown argument " + rest[i] + " (usage: [--images N] [--reps R] [--json FILE])");
  }
  return o;
}

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// The sample, decoded, and the two trained encoders.
struct Sample {
  std::vector<fs::path> files;
  std::vector<std::vector<unsigned char>> jpeg;
  std::vector<cv::Mat1b> images;
  core::SpatialPact plain, sobel;
  double train_plain = 0, train_sobel = 0;
  std::size_t pca_images = 0, per_class_pca = 0;
};

Sample load_sample(const fs::path& root, std::size_t count) {
  Sample s;
  s.files = bench::scene15_sample(root, count);
  const std::size_t n = s.files.size();
  for (const fs::path& f : s.files) {
    s.jpeg.push_back(core::read_file_bytes(f, "an image"));
    s.images.push_back(core::decode_gray(s.jpeg.back(), f));
  }
  // PCA on the first images of each class of the sample (round-robin order:
  // the first 15 k images hold k per class).
  s.per_class_pca = std::min<std::size_t>(5, std::max<std::size_t>(1, n / 15));
  const std::vector<cv::Mat1b> pca_images(s.images.begin(),
                                          s.images.begin() + static_cast<std::ptrdiff_t>(std::min(n, 15 * s.per_class_pca)));
  s.pca_images = pca_images.size();
  core::PactParams plain_params;
  core::PactParams sobel_params;
  sobel_params.sobel = true;
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  s.train_plain = bench::min_seconds([&] { s.plain = core::SpatialPact::train(pca_images, plain_params); }, 1);
  s.train_sobel = bench::min_seconds([&] { s.sobel = core::SpatialPact::train(pca_images, sobel_params); }, 1);
  return s;
}

// Per image on one core, the fastest of `reps` rounds, the stages alternating.
struct PerImage {
  std::vector<double> decode, blocks, pact, pact_sobel, pixels;
};

PerImage per_image_times(const Sample& s, int reps) {
  const std::size_t n = s.files.size();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  PerImage t{std::vector<double>(n, kInf), std::vector<double>(n, kInf), std::vector<double>(n, kInf),
             std::vector<double>(n, kInf), std::vector<double>(n)};
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  std::vector<float> out_plain(static_cast<std::size_t>(s.plain.dimension()));
  std::vector<float> out_sobel(static_cast<std::size_t>(s.sobel.dimension()));
  core::PactBlocks scratch;
  for (int rep = 0; rep < reps; ++rep) {
    for (std::size_t i = 0; i < n; ++i) {
      cv::Mat1b gray;
      t.decode[i] = std::min(t.decode[i], bench::min_seconds([&] { gray = core::decode_gray(s.jpeg[i], s.files[i]); }, 1));
      t.blocks[i] = std::min(t.blocks[i], bench::min_seconds([&] { core::pact_blocks(gray, 2, scratch); }, 1));
      t.pact[i] = std::min(t.pact[i], bench::min_seconds([&] { s.plain.describe(gray, out_plain.data()); }, 1));
      t.pact_sobel[i] = std::min(t.pact_sobel[i], bench::min_seconds([&] { s.sobel.describe(gray, out_sobel.data()); }, 1));
      t.pixels[i] = static_cast<double>(gray.total());
    }
  }
  return t;
}

void print_per_image(const PerImage& t, int reps) {
  const double us = 1e6;
  std::printf("## Spatial PACT feature extraction (%zu 15-scene images, mean %.0f pixels, L = 2, 40 components)\n\n",
              t.pixels.size(), mean(t.pixels));
  std::printf("Per image on one core (fastest of %d rounds per image):\n\n", reps);
  std::cout << "| per image | decode us | blocks us | PACT us | PACT+Sobel us | PACT/decode | images/s (PACT) |\n"
            << "|---|---:|---:|---:|---:|---:|---:|\n";
  auto row = [&](const char* name, double d, double b, double p, double s) {
    std::printf("| %s | %.1f | %.1f | %.1f | %.1f | %.3f | %.0f |\n", name, d * us, b * us, p * us, s * us, p / d, 1.0 / p);
  };
  row("mean", mean(t.decode), mean(t.blocks), mean(t.pact), mean(t.pact_sobel));
  row("median", median(t.decode), median(t.blocks), median(t.pact), median(t.pact_sobel));
  std::cout << "\n(blocks = core::pact_blocks alone: level images, census transforms, block histograms, "
               "normalisation and statistics; PACT adds the 40-component projection.)\n\n";
}

}  // namespace

int main(int argc, char** argv) try {
  const bench::ComparisonArgs args = bench::parse_comparison_args(argc, argv);
  bench::print_machine(std::cout);
  const Options opt = parse(args.rest);
  const auto root = bench::scene15_or_skip("bench_pact_compare", args);
  if (!root) return 0;
  cv::setNumThreads(1);  // no OpenCV worker threads inside decode / Sobel
  const Sample s = load_sample(*root, opt.images);
  const std::size_t n = s.files.size();
  const PerImage t = per_image_times(s, opt.reps);

  // Throughput of describe_all with 1 and 2 threads (and decode, serial).
  auto throughput = [&](const core::SpatialPact& encoder, int threads) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    core::RowMatrixF f;
    return bench::min_seconds([&] { f = encoder.describe_all(s.images); }, opt.reps);
  };
  const double all_plain_1 = throughput(s.plain, 1);
  const double all_plain_2 = throughput(s.plain, 2);
  const double all_sobel_1 = throughput(s.sobel, 1);
  const double all_sobel_2 = throughput(s.sobel, 2);
  const double all_decode = bench::min_seconds(
      [&] {
        for (std::size_t i = 0; i < n; ++i) (void)core::decode_gray(s.jpeg[i], s.files[i]);
      },
      opt.reps);

  print_per_image(t, opt.reps);
  std::printf("Throughput of describe_all over the %zu decoded images (fastest of %d runs):\n\n", n, opt.reps);
  std::cout << "| encoder | 1 thread images/s | 2 threads images/s | speed-up |\n|---|---:|---:|---:|\n";
  const double dn = static_cast<double>(n);
  std::printf("| PACT (1302 dims) | %.0f | %.0f | %.2f |\n", dn / all_plain_1, dn / all_plain_2, all_plain_1 / all_plain_2);
  std::printf("| PACT + Sobel (2604 dims) | %.0f | %.0f | %.2f |\n", dn / all_sobel_1, dn / all_sobel_2,
              all_sobel_1 / all_sobel_2);
  std::printf("| JPEG decode (serial loop) | %.0f | | |\n\n", dn / all_decode);
  std::printf("PCA training on %zu images (%zu per class), one thread: %.1f ms (Sobel variant: %.1f ms).\n\n",
              s.pca_images, s.per_class_pca, s.train_plain * 1e3, s.train_sobel * 1e3);
  const double per_core = dn / all_plain_1;
  std::printf("Target >= 2000 images/s per core (PACT, L = 2, excluding decode): %.0f images/s, %s.\n\n", per_core,
              per_core >= 2000 ? "met" : "NOT met");

  const std::vector<bench::ComparisonRow> rows = {
      {"spatial PACT L=2 per image (" + std::to_string(n) + " images, " + std::to_string(std::lround(mean(t.pixels))) +
           " px)",
       mean(t.pact), "JPEG decode (cv::imdecode)", mean(t.decode)},
      {"spatial PACT+Sobel L=2 per image (" + std::to_string(n) + " images)", mean(t.pact_sobel),
       "JPEG decode (cv::imdecode)", mean(t.decode)},
      {"spatial PACT describe_all, 2 threads (" + std::to_string(n) + " images)", all_plain_2, "same, 1 thread",
       all_plain_1},
  };
  bench::print_markdown(std::cout, rows);
  if (args.json) bench::write_json(*args.json, rows);
  return 0;
} catch (const std::exception& e) {
  std::cerr << "bench_pact_compare: " << e.what() << "\n";
  return 1;
}
