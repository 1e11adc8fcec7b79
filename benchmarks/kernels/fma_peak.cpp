// The floating-point ceiling of one core, against which the hot loops are
// judged: how many 8-float (ymm) multiply-adds per second the core issues
// when nothing else limits it (12 independent accumulators, one operand
// read from L1 as the codeword-assignment kernel reads its table rows,
// kernels/isa/query_kernels.cpp), how many additions, both kinds mixed
// (whether additions run on pipes of their own beside the multiply-adds),
// and the assignment kernel's own step (the bin and the value of each
// non-zero loaded beside its 4 table rows). From the multiply-add rate it
// gives the highest assignment rate any exact float kernel could reach for
// patches of --nnz non-zeros against --words codewords: nnz x ceil(words / 8)
// ymm multiply-adds per patch.
//
//   fma_peak [--nnz 79.8] [--words 200] [--seconds 0.5]
//
// One thread; each figure is the best of 5 runs of about --seconds each.
// Needs AVX2 and FMA (exits 1 on a CPU without them); also measures zmm
// when the CPU has AVX-512F.
#include <immintrin.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <cstdint>
#include <string>

#include "core/isa.hpp"

namespace {

constexpr int kAccumulators = 12;  // as the AVX2 assignment kernel: 3 chains x 4 ymm
constexpr long kInner = 1 << 14;   // iterations between clock reads

// The first lane of the sum of the accumulators (keeps them alive).
__attribute__((target("avx2,fma"), always_inline)) inline double first_lane_of_sum(const __m256* acc) {
  __m256 s = acc[0];
  for (int i = 1; i < kAccumulators; ++i) s = _mm256_add_ps(s, acc[i]);
  return _mm256_cvtss_f32(s);
}

enum class Op { multiply_add, add, alternating };

// One operand from a 32 KB table in L1, a row per step as the assignment
// kernel reads it (4 ymm of one row into 4 accumulators, 3 chains), with
// multiply-adds, additions (a value of 1 needs no multiplication), or both
// alternating on the same accumulators (if additions had pipes of their
// own, that would issue more operations per second than either alone).
template <Op K>
__attribute__((target("avx2,fma"), noinline)) double l1_loop(long loops, const float* table) {
  __m256 acc[kAccumulators];
  for (int i = 0; i < kAccumulators; ++i) acc[i] = _mm256_setzero_ps();
  const __m256 x = _mm256_set1_ps(3.0f);
  for (long l = 0; l < loops; ++l) {
    const float* row = table + (l & 63) * 128;  // 64 rows x 3 chains x 32 floats = 24 KB
    for (int c = 0; c < 3; ++c)
      for (int v = 0; v < 4; ++v) {
        const __m256 t = _mm256_loadu_ps(row + c * 32 + v * 8);
        const bool multiply = K == Op::multiply_add || (K == Op::alternating && (c + v) % 2 == 0);
        acc[c * 4 + v] = multiply ? _mm256_fmadd_ps(x, t, acc[c * 4 + v]) : _mm256_add_ps(t, acc[c * 4 + v]);
      }
  }
  return first_lane_of_sum(acc);
}

// The assignment kernel's step (kernels/isa/query_kernels.cpp, AVX2): per
// non-zero, its bin (a byte) and its value (a broadcast float) read from
// memory, then 4 multiply-adds with 4 rows of the table from L1, the
// non-zeros dealt to 3 chains of 4 accumulators: 6 loads per 4 multiply-adds.
__attribute__((target("avx2,fma"), noinline)) double kernel_step(long loops, const float* table, const std::uint8_t* bins,
                                                               const float* values) {
  __m256 acc[kAccumulators];
  for (int i = 0; i < kAccumulators; ++i) acc[i] = _mm256_setzero_ps();
  for (long l = 0; l < loops; ++l) {
    const long t0 = (l * 3) & 255;
    for (int c = 0; c < 3; ++c) {
      const __m256 x = _mm256_broadcast_ss(values + t0 + c);
      const float* row = table + static_cast<std::ptrdiff_t>(bins[t0 + c]) * 16;
      for (int v = 0; v < 4; ++v) {
        const float* r = row + (v / 2) * 4096 + (v % 2) * 8;  // 2 blocks of 256 x 16 floats
        acc[c * 4 + v] = _mm256_fmadd_ps(x, _mm256_loadu_ps(r), acc[c * 4 + v]);
      }
    }
  }
  return first_lane_of_sum(acc);
}

// zmm multiply-adds, one operand from L1 (AVX-512 machines).
__attribute__((target("avx512f"), noinline)) double fma_l1_zmm(long loops, const float* table) {
  __m512 acc[kAccumulators];
  for (int i = 0; i < kAccumulators; ++i) acc[i] = _mm512_setzero_ps();
  const __m512 x = _mm512_set1_ps(3.0f);
  for (long l = 0; l < loops; ++l) {
    const float* row = table + (l & 31) * 192;  // 32 rows x 12 zmm = 24 KB
    for (int i = 0; i < kAccumulators; ++i) acc[i] = _mm512_fmadd_ps(x, _mm512_loadu_ps(row + i * 16), acc[i]);
  }
  __m512 s = acc[0];
  for (int i = 1; i < kAccumulators; ++i) s = _mm512_add_ps(s, acc[i]);
  alignas(64) float lanes[16];  // not _mm512_reduce_add_ps: GCC 12 warns inside its header
  _mm512_store_ps(lanes, s);
  return lanes[0] + lanes[15];
}

// Vector operations per second of `kernel` (kAccumulators per loop), best of 5.
template <class Kernel>
double rate(Kernel kernel, double seconds) {
  double best = 0;
  double sink = 0;
  for (int run = 0; run < 5; ++run) {
    long loops = 0;
    const auto start = std::chrono::steady_clock::now();
    double elapsed = 0;
    while (elapsed < seconds) {
      sink += kernel(kInner);
      loops += kInner;
      elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    best = std::max(best, static_cast<double>(loops) * kAccumulators / elapsed);
  }
  if (sink == 12345.678) std::puts("");  // keeps the results alive
  return best;
}

double number_after(int argc, char** argv, const char* flag, double fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], flag) == 0) return std::atof(argv[i + 1]);
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    std::fprintf(stderr, "fma_peak: this CPU has no AVX2 + FMA\n");
    return 1;
  }
  const double nnz = number_after(argc, argv, "--nnz", 79.8);
  const double words = number_after(argc, argv, "--words", 200);
  const double seconds = number_after(argc, argv, "--seconds", 0.5);
  alignas(64) static float table[64 * 128];
  for (int i = 0; i < 64 * 128; ++i) table[i] = static_cast<float>(i % 97);
  // The kernel step's table: 2 blocks of 256 bins x 16 codewords (32 KB), random bins.
  alignas(64) static float blocks[2 * 256 * 16];
  for (int i = 0; i < 2 * 256 * 16; ++i) blocks[i] = static_cast<float>(i % 89);
  static std::uint8_t bins[512];
  static float values[512];
  for (int i = 0; i < 512; ++i) {
    bins[i] = static_cast<std::uint8_t>((i * 151 + 7) % 256);
    values[i] = static_cast<float>(1 + i % 13);
  }

  std::printf("CPU: %s; one thread, best of 5 runs of %.2f s each\n\n", centrist::core::cpu_model_name().c_str(), seconds);
  std::printf("| operation (12 independent accumulators) | G vector operations/s | G float operations/s |\n");
  std::printf("|---|---:|---:|\n");
  // Float operations: 2 per lane of a multiply-add.
  const auto row = [](const char* what, double ops, int lanes) {
    std::printf("| %s | %.2f | %.1f |\n", what, ops / 1e9, ops * lanes * 2 / 1e9);
  };
  const double fma = rate([&](long n) { return l1_loop<Op::multiply_add>(n, table); }, seconds);
  row("ymm multiply-add, one operand from L1", fma, 8);
  const double add = rate([&](long n) { return l1_loop<Op::add>(n, table); }, seconds);
  std::printf("| ymm add, one operand from L1 | %.2f | %.1f |\n", add / 1e9, add * 8 / 1e9);
  const double mixed = rate([&](long n) { return l1_loop<Op::alternating>(n, table); }, seconds);
  std::printf("| ymm multiply-add and add alternating, one operand from L1 | %.2f | - |\n", mixed / 1e9);
  const double step = rate([&](long n) { return kernel_step(n, blocks, bins, values); }, seconds);
  row("ymm multiply-add as the assignment kernel (bin and value loaded per 4)", step, 8);
  if (__builtin_cpu_supports("avx512f")) {
    const double zmm = rate([&](long n) { return fma_l1_zmm(n, table); }, seconds);
    row("zmm multiply-add, one operand from L1", zmm, 16);
  }
  const double per_patch = nnz * std::ceil(words / 8.0);
  std::printf("\nExact float assignment of patches of %.1f non-zeros to %.0f codewords: %.0f ymm multiply-adds per patch;\n"
              "at the L1 multiply-add rate above, at most %.2f M patches/s per core (multiply-adds only, nothing else).\n",
              nnz, words, per_patch, fma / per_patch / 1e6);
  return 0;
}
