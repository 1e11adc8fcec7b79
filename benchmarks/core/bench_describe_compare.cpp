// bench_describe_compare: on the same 15-scene JPEG files, in one run and on
// one core, times
//   - JPEG decode to gray (core::decode_gray: cv::imdecode + conversion),
//   - the census transform alone (core::census_transform),
//   - dense CENTRIST (core::dense_centrist: census transform, 8x8 cell
//     histograms, their 2x2 sums, per-patch variances),
//   - the naive per-patch loop (core::dense_centrist_naive),
// and prints a Markdown table of per-image times and the ratios
// dense/decode and naive/dense, then the comparison rows of the suite
// convention (benchmarks/README.md; --json FILE writes them).
//
//   bench_describe_compare [--images N] [--reps R] [--json FILE]
//
// Each image's time is its fastest of R rounds; the methods alternate
// within a round, so machine noise hits all of them alike. Images are taken
// round-robin over the classes (CENTRIST_SCENE15 or the CMake default
// path); without the dataset the program says so and exits 0.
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
#include "core/census_transform.hpp"
#include "core/dense_grid.hpp"
#include "core/file_bytes.hpp"
#include "core/image.hpp"

namespace fs = std::filesystem;
using namespace centrist;

namespace {

struct Options {
  std::size_t images = 45;  // 3 per class
  int reps = 7;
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

template <class F>
double time_once(F&& f) {
  return bench::min_seconds(f, 1);
}

}  // namespace

int main(int argc, char** argv) try {
  const bench::ComparisonArgs args = bench::parse_comparison_args(argc, argv);
  bench::print_machine(std::cout);
  const Options opt = parse(args.rest);
  const auto root = bench::scene15_or_skip("bench_describe_compare", args);
  if (!root) return 0;
  // One core, as the targets are stated: no TBB or OpenCV worker threads.
  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  cv::setNumThreads(1);

  const std::vector<fs::path> files = bench::scene15_sample(*root, opt.images);
  std::vector<std::vector<unsigned char>> jpeg;
  for (const fs::path& f : files) jpeg.push_back(core::read_file_bytes(f, "an image"));
  const std::size_t n = files.size();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> decode(n, kInf), census(n, kInf), dense(n, kInf), naive(n, kInf);
  std::vector<double> pixels(n), patches(n);

  for (int rep = 0; rep < opt.reps; ++rep) {
    for (std::size_t i = 0; i < n; ++i) {
      cv::Mat1b gray;
      decode[i] = std::min(decode[i], time_once([&] { gray = core::decode_gray(jpeg[i], files[i]); }));
      cv::Mat1b ct;
      census[i] = std::min(census[i], time_once([&] { ct = core::census_transform(gray); }));
      core::DenseDescriptors fast, slow;
      dense[i] = std::min(dense[i], time_once([&] { fast = core::dense_centrist(gray); }));
      naive[i] = std::min(naive[i], time_once([&] { slow = core::dense_centrist_naive(gray); }));
      if (rep == 0) {
        if (fast.histograms != slow.histograms || fast.variances != slow.variances) {
          std::cerr << "bench_describe_compare: dense and naive descriptors differ on " << files[i] << "\n";
          return 2;
        }
        pixels[i] = static_cast<double>(gray.total());
        patches[i] = static_cast<double>(fast.count());
      }
    }
  }

  const double us = 1e6;
  std::cout << "## Dense CENTRIST vs JPEG decode and the naive loop (" << n << " 15-scene images, one core, "
            << "fastest of " << opt.reps << " rounds per image)\n\n";
  std::printf("Mean image: %.0f pixels, %.0f patches (16x16, step 8).\n\n", mean(pixels), mean(patches));
  std::cout << "| per image | decode us | census us | dense us | naive us | dense/decode | naive/dense |\n"
            << "|---|---:|---:|---:|---:|---:|---:|\n";
  auto row = [&](const char* name, double d, double c, double f, double s) {
    std::printf("| %s | %.1f | %.1f | %.1f | %.1f | %.3f | %.2f |\n", name, d * us, c * us, f * us, s * us, f / d, s / f);
  };
  row("mean", mean(decode), mean(census), mean(dense), mean(naive));
  row("median", median(decode), median(census), median(dense), median(naive));
  std::cout << "\n";

  char stage[128];
  std::snprintf(stage, sizeof stage, "dense CENTRIST per image (%zu images, %.0f px)", n, mean(pixels));
  const std::vector<bench::ComparisonRow> rows = {
      {stage, mean(dense), "JPEG decode (cv::imdecode)", mean(decode)},
      {stage, mean(dense), "naive per-patch loop", mean(naive)},
  };
  bench::print_markdown(std::cout, rows);
  if (args.json) bench::write_json(*args.json, rows);
  return 0;
} catch (const std::exception& e) {
  std::cerr << "bench_describe_compare: " << e.what() << "\n";
  return 1;
}
