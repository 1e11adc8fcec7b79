// Micro-benchmarks of the core kernels over square images of 64 to 1024 px a
// side, backing the costs stated in core/census_transform.hpp and
// core/dense_grid.hpp (all O(W H): see the BigO lines of the output).
// Items processed = pixels, so items/s compare directly across kernels.
//
//   bench_core --benchmark_filter=Dense
//
// The image is the first 15-scene image resized to each size (a synthetic
// scene when the dataset is absent). Run on one core: every kernel here is
// serial at these sizes.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "benchmarks/tools/gbench_main.hpp"
#include "benchmarks/core/bench_images.hpp"
#include "core/census_transform.hpp"
#include "core/dense_grid.hpp"
#include "core/image.hpp"
#include "core/large_pages.hpp"

namespace {

using namespace centrist;

constexpr int kMinSide = 64;
constexpr int kMaxSide = 1024;

void set_counters(benchmark::State& state, int side) {
  const auto pixels = static_cast<std::int64_t>(side) * side;
  state.SetItemsProcessed(state.iterations() * pixels);
  state.SetComplexityN(pixels);
}

void BM_CensusTransform(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const cv::Mat1b gray = bench::bench_image(side, side);
  for (auto _ : state) {
    cv::Mat1b ct = core::census_transform(gray);
    benchmark::DoNotOptimize(ct.data);
    benchmark::ClobberMemory();
  }
  set_counters(state, side);
}

void BM_DenseCentrist(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const cv::Mat1b gray = bench::bench_image(side, side);
  for (auto _ : state) {
    core::DenseDescriptors d = core::dense_centrist(gray);
    benchmark::DoNotOptimize(d.histograms.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, side);
  state.counters["patches"] = static_cast<double>(core::patches_along(side, {}) * core::patches_along(side, {}));
}

void BM_DenseCentristNaive(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const cv::Mat1b gray = bench::bench_image(side, side);
  for (auto _ : state) {
    core::DenseDescriptors d = core::dense_centrist_naive(gray);
    benchmark::DoNotOptimize(d.histograms.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, side);
}

// The floor under any dense descriptor: read every pixel once and write the
// patches x 256 uint16 output once (uninitialised memory), with no counting
// at all. Vectorised at the build's baseline level (SSE4.2), where the
// kernels run at the level chosen at start-up: on a wider machine the floor
// is a little higher than what that level could do.
std::uint32_t sum_pixels(const std::uint8_t* p, std::size_t n) {
  std::uint32_t s = 0;
  for (std::size_t i = 0; i < n; ++i) s += p[i];
  return s;
}

void fill_u16(std::uint16_t* out, std::uint16_t value, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint16_t>(value + (i & 1));
}

void BM_ReadPixelsWriteOutput(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const cv::Mat1b gray = bench::bench_image(side, side);
  const auto n = static_cast<std::size_t>(core::patches_along(side, {})) * core::patches_along(side, {});
  for (auto _ : state) {
    std::uint32_t sum = 0;
    for (int y = 0; y < gray.rows; ++y) sum += sum_pixels(gray.ptr(y), static_cast<std::size_t>(gray.cols));
    std::unique_ptr<std::uint16_t[]> out(new std::uint16_t[n * core::kCentristBins]);
    fill_u16(out.get(), static_cast<std::uint16_t>(sum), n * core::kCentristBins);
    benchmark::DoNotOptimize(out.get());
    benchmark::ClobberMemory();
  }
  set_counters(state, side);
}

// JPEG decode to gray (core::decode_gray, OpenCV imdecode) of the same
// image encoded at quality 90.
void BM_DecodeJpeg(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const cv::Mat1b gray = bench::bench_image(side, side);
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", gray, jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
  for (auto _ : state) {
    cv::Mat1b g = core::decode_gray(jpeg, "bench.jpg");
    benchmark::DoNotOptimize(g.data);
    benchmark::ClobberMemory();
  }
  set_counters(state, side);
  state.counters["jpeg_bytes"] = static_cast<double>(jpeg.size());
}

#define CENTRIST_SIZES RangeMultiplier(2)->Range(kMinSide, kMaxSide)->Complexity(benchmark::oN)
// First touch of fresh memory, as loading a model does (a 24 MB model
// decodes into as much new memory): a std::vector against a LargeVector
// (core/large_pages.hpp: huge pages requested), 64 MB allocated, filled and
// freed per iteration. The ratio is the page-fault cost of the machine.
template <class Vector>
void BM_FirstTouch(benchmark::State& state) {
  const std::size_t n = (std::size_t{64} << 20) / sizeof(std::uint32_t);
  for (auto _ : state) {
    Vector v(n);  // value-initialised: every page is written
    benchmark::DoNotOptimize(v.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(n * 4));
}
BENCHMARK(BM_FirstTouch<std::vector<std::uint32_t>>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FirstTouch<core::LargeVector<std::uint32_t>>)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_CensusTransform)->CENTRIST_SIZES;
BENCHMARK(BM_DenseCentrist)->CENTRIST_SIZES;
BENCHMARK(BM_DenseCentristNaive)->CENTRIST_SIZES;
BENCHMARK(BM_ReadPixelsWriteOutput)->CENTRIST_SIZES;
BENCHMARK(BM_DecodeJpeg)->CENTRIST_SIZES;

}  // namespace

int main(int argc, char** argv) { return centrist::bench::gbench_main(argc, argv); }
