// Every instruction-set level of core/ gives the same bits as the lowest
// one, entry by entry of the dispatch table (core/isa_kernels.hpp). Levels
// the machine cannot run are skipped.
#include "core/isa_kernels.hpp"

#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace centrist::core::detail {
namespace {

std::vector<IsaLevel> runnable_levels() {
  std::vector<IsaLevel> out;
  for (IsaLevel l : {IsaLevel::generic, IsaLevel::sse4, IsaLevel::avx2, IsaLevel::avx512})
    if (isa_level_runs(l)) out.push_back(l);
  return out;
}

class CoreIsaLevels : public ::testing::Test {
 protected:
  void SetUp() override {
    levels_ = runnable_levels();
    if (levels_.size() < 2) GTEST_SKIP() << "only one level runs here";
  }
  const IsaKernels& base() const { return isa_kernels(levels_.front()); }
  std::vector<std::uint8_t> bytes(std::size_t n, int range = 256) {
    std::vector<std::uint8_t> v(n);
    for (auto& x : v) x = static_cast<std::uint8_t>(rng_() % static_cast<unsigned>(range));
    return v;
  }
  std::vector<IsaLevel> levels_;
  std::mt19937 rng_{99};
};

TEST_F(CoreIsaLevels, CensusRow) {
  for (int n : {1, 15, 16, 17, 63, 64, 65, 300}) {
    // Few grey levels: many ties, the case where >= and > differ.
    const std::vector<std::uint8_t> up = bytes(static_cast<std::size_t>(n) + 2, 4), mid = bytes(up.size(), 4),
                                    down = bytes(up.size(), 4);
    std::vector<std::uint8_t> expected(static_cast<std::size_t>(n)), got(expected.size());
    base().census_row(up.data(), mid.data(), down.data(), expected.data(), n);
    for (IsaLevel l : levels_) {
      isa_kernels(l).census_row(up.data(), mid.data(), down.data(), got.data(), n);
      EXPECT_EQ(got, expected) << to_string(l) << " n " << n;
    }
  }
}

TEST_F(CoreIsaLevels, CountAdditions) {
  const std::size_t n = 777;
  const std::vector<std::uint8_t> a = bytes(n, 100), b = bytes(n, 100);
  const auto run = [&](const IsaKernels& k) {
    std::vector<std::uint8_t> d8(n, 3);
    std::vector<std::uint16_t> d16(n, 5), e16(n, 7), f16(n);
    k.add2_u8(d8.data(), a.data(), b.data(), n);
    k.add_into_u8(d8.data(), a.data(), n);
    k.add2_u8_u16(d16.data(), a.data(), b.data(), n);
    k.add_into_u8_u16(e16.data(), b.data(), n);
    k.add2_u16(f16.data(), d16.data(), e16.data(), n);
    k.add_into_u16(f16.data(), d16.data(), n);
    std::vector<std::uint8_t> cells(a), hs(n - 256);
    k.add_pairs_and_clear(hs.data(), cells.data(), n - 256);
    std::vector<std::uint32_t> out(f16.begin(), f16.end());
    out.insert(out.end(), d8.begin(), d8.end());
    out.insert(out.end(), cells.begin(), cells.end());
    out.insert(out.end(), hs.begin(), hs.end());
    return out;
  };
  const std::vector<std::uint32_t> expected = run(base());
  for (IsaLevel l : levels_) EXPECT_EQ(run(isa_kernels(l)), expected) << to_string(l);
}

TEST_F(CoreIsaLevels, MomentsAndVariances) {
  const std::size_t stride = 100;
  const std::vector<std::uint8_t> g = bytes(stride * 8);
  std::vector<std::uint32_t> sum(64), sq(64);
  for (std::size_t i = 0; i < sum.size(); ++i) {
    sum[i] = static_cast<std::uint32_t>(rng_() % 65281);
    sq[i] = sum[i] * 200 + static_cast<std::uint32_t>(rng_() % 1000);
  }
  const auto run = [&](const IsaKernels& k) {
    std::vector<std::uint32_t> s(8), q(8), cs(stride, 1), cq(stride, 2);
    k.cell_moments_8x8(g.data() + 3, stride, s.data(), q.data());
    k.add_pixel_moments(g.data(), cs.data(), cq.data(), stride);
    std::vector<float> v256(sum.size()), v255(sum.size());
    k.variances_of(sum.data(), sq.data(), 256.0, v256.data(), sum.size());
    k.variances_of(sum.data(), sq.data(), 255.0, v255.data(), sum.size());
    std::vector<std::uint32_t> out;
    for (const auto* part : {&s, &q, &cs, &cq})
      for (const std::uint32_t x : *part) out.push_back(x);
    for (const float* f : {v256.data(), v255.data()}) {
      for (std::size_t i = 0; i < sum.size(); ++i) {
        std::uint32_t bits;
        std::memcpy(&bits, f + i, sizeof bits);
        out.push_back(bits);
      }
    }
    return out;
  };
  const std::vector<std::uint32_t> expected = run(base());
  for (IsaLevel l : levels_) EXPECT_EQ(run(isa_kernels(l)), expected) << to_string(l);
}

}  // namespace
}  // namespace centrist::core::detail
