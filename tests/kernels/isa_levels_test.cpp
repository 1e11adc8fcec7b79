// Every instruction-set level of kernels/ gives the same bits as the lowest
// one, entry by entry of the dispatch table (kernels/isa_kernels.hpp), on
// random inputs of awkward sizes. Levels the machine cannot run are skipped.
#include "kernels/isa_kernels.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace centrist::kernels::detail {
namespace {

using core::IsaLevel;

std::vector<IsaLevel> runnable_levels() {
  std::vector<IsaLevel> out;
  for (IsaLevel l : {IsaLevel::generic, IsaLevel::sse4, IsaLevel::avx2, IsaLevel::avx512})
    if (core::isa_level_runs(l)) out.push_back(l);
  return out;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// Sparse patches: bins ascending, values in [1, vmax].
struct Patches {
  std::vector<std::uint8_t> bins;
  std::vector<std::uint16_t> values;
  std::vector<std::uint32_t> offsets{0};
};

Patches random_patches(std::size_t n, int vmax, std::mt19937& rng) {
  Patches p;
  for (std::size_t i = 0; i < n; ++i) {
    for (int b = static_cast<int>(rng() % 7); b < 256; b += 1 + static_cast<int>(rng() % 9)) {
      p.bins.push_back(static_cast<std::uint8_t>(b));
      p.values.push_back(static_cast<std::uint16_t>(1 + rng() % static_cast<unsigned>(vmax)));
    }
    p.offsets.push_back(static_cast<std::uint32_t>(p.bins.size()));
  }
  return p;
}

class IsaLevels : public ::testing::Test {
 protected:
  void SetUp() override {
    levels_ = runnable_levels();
    ASSERT_FALSE(levels_.empty());
    if (levels_.size() == 1) GTEST_SKIP() << "only one level runs here (" << core::to_string(levels_[0]) << ")";
  }
  const IsaKernels& base() const { return isa_kernels(levels_.front()); }
  std::vector<IsaLevel> levels_;
  std::mt19937 rng_{2024};
};

TEST_F(IsaLevels, FloatPairKernels) {
  for (std::size_t n : {1u, 15u, 16u, 17u, 255u, 6200u}) {
    std::uniform_real_distribution<float> u(-1.0f, 3.0f);
    std::vector<float> a(n), b0(n), b1(n), b2(n), b3(n);
    for (auto* v : {&a, &b0, &b1, &b2, &b3})
      for (float& x : *v) x = u(rng_) > 1.5f ? 0.0f : u(rng_);
    const float* b[4] = {b0.data(), b1.data(), b2.data(), b3.data()};
    const auto run = [&](const IsaKernels& k) {
      std::vector<float> out;
      for (auto f : {k.hik, k.dot, k.squared_distance, k.chi2, k.l1_distance}) out.push_back(f(a.data(), b0.data(), n));
      for (auto f : {k.hik_x4, k.dot_x4, k.squared_distance_x4, k.chi2_x4}) {
        float o[4];
        f(a.data(), b, n, o);
        out.insert(out.end(), o, o + 4);
      }
      return out;
    };
    const std::vector<float> expected = run(base());
    for (IsaLevel l : levels_) EXPECT_TRUE(same_bits(run(isa_kernels(l)), expected)) << core::to_string(l) << " n " << n;
  }
}

TEST_F(IsaLevels, IntegerPairKernels) {
  for (std::size_t n : {1u, 31u, 32u, 33u, 256u, 20000u}) {
    std::vector<std::uint8_t> a(n), b0(n), b1(n), b2(n), b3(n);
    for (auto* v : {&a, &b0, &b1, &b2, &b3})
      for (auto& x : *v) x = static_cast<std::uint8_t>(rng_() % 256);
    std::vector<std::uint16_t> a16(n), c16(n);
    for (std::size_t i = 0; i < n; ++i) {
      a16[i] = static_cast<std::uint16_t>(rng_() % 2049);
      c16[i] = static_cast<std::uint16_t>(rng_() % 2049);
    }
    const std::uint8_t* b[4] = {b0.data(), b1.data(), b2.data(), b3.data()};
    const auto run = [&](const IsaKernels& k) {
      std::vector<std::uint32_t> out(4);
      k.hik_u8_x4(a.data(), b, n, out.data());
      if (n <= 256) out.push_back(k.dot_u16(a16.data(), c16.data(), n));
      out.push_back(k.hik_u16(a16.data(), c16.data(), n));
      return out;
    };
    const std::vector<std::uint32_t> expected = run(base());
    for (IsaLevel l : levels_) EXPECT_EQ(run(isa_kernels(l)), expected) << core::to_string(l) << " n " << n;
  }
}

TEST_F(IsaLevels, AddRows) {
  for (std::size_t M : {1u, 3u, 15u, 105u}) {
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    std::vector<std::vector<double>> rows(9, std::vector<double>(2 * M));
    std::vector<const double*> ptr;
    for (auto& r : rows) {
      for (double& x : r) x = u(rng_);
      ptr.push_back(r.data());
    }
    std::vector<double> s(rows.size());
    for (double& x : s) x = u(rng_);
    const auto run = [&](const IsaKernels& k) {
      std::vector<double> out(M, 0.25);
      k.add_rows(ptr.data(), s.data(), ptr.size(), M, out.data());
      return out;
    };
    const std::vector<double> expected = run(base());
    for (IsaLevel l : levels_) EXPECT_TRUE(same_bits(run(isa_kernels(l)), expected)) << core::to_string(l);
  }
}

TEST_F(IsaLevels, SparseDotAndNearest) {
  for (int k : {1, 16, 17, 200, 431}) {
    const int mpad = (k + kBlock - 1) / kBlock * kBlock;
    std::vector<float> table(256 * static_cast<std::size_t>(mpad));
    for (float& x : table) x = static_cast<float>(rng_() % 4096);
    std::vector<double> norms(static_cast<std::size_t>(k));
    for (double& x : norms) x = static_cast<double>(rng_() % 100000000);
    const std::vector<float> rounded(norms.begin(), norms.end());
    const Patches p = random_patches(40, 128, rng_);
    const auto run = [&](const IsaKernels& kt) {
      std::vector<float> out;
      std::vector<int> nearest;
      std::vector<float> dots(static_cast<std::size_t>(mpad)), block(kBlock);
      for (std::size_t q = 0; q + 1 < p.offsets.size(); ++q) {
        const auto z = static_cast<int>(p.offsets[q + 1] - p.offsets[q]);
        const std::uint8_t* b = p.bins.data() + p.offsets[q];
        const std::uint16_t* v = p.values.data() + p.offsets[q];
        kt.sparse_dot(b, v, z, table.data(), mpad, dots.data());
        out.insert(out.end(), dots.begin(), dots.end());
        kt.sparse_dot_block(b, v, z, table.data(), mpad, mpad / kBlock - 1, block.data());
        out.insert(out.end(), block.begin(), block.end());
        double best = 0;
        nearest.push_back(kt.nearest_scaled(dots.data(), norms.data(), rounded.data(), 4.0, k, &best));
        out.push_back(static_cast<float>(best));
      }
      return std::make_pair(out, nearest);
    };
    const auto expected = run(base());
    for (IsaLevel l : levels_) {
      const auto got = run(isa_kernels(l));
      EXPECT_TRUE(same_bits(got.first, expected.first)) << core::to_string(l) << " k " << k;
      EXPECT_EQ(got.second, expected.second) << core::to_string(l) << " k " << k;
    }
  }
}

// The block-major many-query kernel: the same dots as sparse_dot query by
// query (exact integers), on every level, for K not a multiple of the
// passes' blocks, K = 1 and K > 1000.
TEST_F(IsaLevels, SparseDotManyEqualsSparseDot) {
  for (int k : {1, 16, 17, 48, 200, 431, 1100}) {
    const int mpad = (k + kBlock - 1) / kBlock * kBlock, blocks = mpad / kBlock;
    std::vector<float> table(256 * static_cast<std::size_t>(mpad)), blocked(table.size());
    for (int d = 0; d < 256; ++d)
      for (int m = 0; m < mpad; ++m) {
        const auto x = static_cast<float>(rng_() % 4096);
        table[static_cast<std::size_t>(d * mpad + m)] = x;
        blocked[static_cast<std::size_t>((m / kBlock * 256 + d) * kBlock + m % kBlock)] = x;
      }
    const Patches p = random_patches(37, 128, rng_);
    const std::vector<float> values(p.values.begin(), p.values.end());
    const std::size_t n = p.offsets.size() - 1;
    std::vector<float> expected(n * static_cast<std::size_t>(mpad));
    for (std::size_t q = 0; q < n; ++q)
      base().sparse_dot(p.bins.data() + p.offsets[q], p.values.data() + p.offsets[q],
                        static_cast<int>(p.offsets[q + 1] - p.offsets[q]), table.data(), mpad,
                        expected.data() + q * static_cast<std::size_t>(mpad));
    const DotQueries queries{p.bins.data(), values.data(), p.offsets.data(), n};
    for (IsaLevel l : levels_) {
      std::vector<float> got(expected.size(), -1.0f);
      isa_kernels(l).sparse_dot_many(queries, blocked.data(), blocks, got.data());
      EXPECT_TRUE(same_bits(got, expected)) << core::to_string(l) << " k " << k;
    }
  }
}

// Ties: the first index of the smallest score on every level.
TEST_F(IsaLevels, NearestTakesTheFirstOfEqualScores) {
  const int k = 37;
  std::vector<float> dots(48, 0.0f);
  std::vector<double> norms(static_cast<std::size_t>(k), 5.0);
  for (int first : {0, 3, 8, 21, 36}) {
    std::fill(norms.begin(), norms.end(), 5.0);
    for (int j = first; j < k; j += 4) norms[static_cast<std::size_t>(j)] = 1.0;
    for (IsaLevel l : levels_) {
      double best = 0;
      const std::vector<float> rounded(norms.begin(), norms.end());
      EXPECT_EQ(isa_kernels(l).nearest_scaled(dots.data(), norms.data(), rounded.data(), 2.0, k, &best), first)
          << core::to_string(l);
      EXPECT_EQ(best, 1.0);
    }
  }
}

// Scores that float cannot tell apart: norms near 2^45 (float keeps 24
// bits, so neighbours 1 apart round to one float) with dots that put the
// true minimum 1 below others; the screened selection gives the index and
// score of scoring every codeword in double, on every level.
TEST_F(IsaLevels, NearestDecidesNearTiesInDouble) {
  const double big = std::ldexp(1.0, 45);
  for (int trial = 0; trial < 200; ++trial) {
    const int k = 1 + static_cast<int>(rng_() % 300);
    std::vector<float> dots(static_cast<std::size_t>(k));
    std::vector<double> norms(static_cast<std::size_t>(k));
    for (int m = 0; m < k; ++m) {
      dots[static_cast<std::size_t>(m)] = static_cast<float>(rng_() % 8);
      norms[static_cast<std::size_t>(m)] = big + static_cast<double>(rng_() % 64) + 2.0 * dots[static_cast<std::size_t>(m)];
    }
    const std::vector<float> rounded(norms.begin(), norms.end());
    int expected = 0;
    double expected_score = std::numeric_limits<double>::infinity();
    for (int m = 0; m < k; ++m) {
      const double s = norms[static_cast<std::size_t>(m)] - 2.0 * dots[static_cast<std::size_t>(m)];
      if (s < expected_score) {
        expected_score = s;
        expected = m;
      }
    }
    for (IsaLevel l : levels_) {
      double best = 0;
      EXPECT_EQ(isa_kernels(l).nearest_scaled(dots.data(), norms.data(), rounded.data(), 2.0, k, &best), expected)
          << core::to_string(l) << " k " << k;
      EXPECT_EQ(best, expected_score) << core::to_string(l);
    }
  }
}

TEST_F(IsaLevels, HikTablesAndQueries) {
  const int V = 37, k = 37, mpad = 48;
  const std::size_t entries = 256 * static_cast<std::size_t>(V) * mpad;
  std::vector<std::uint32_t> counts(entries);
  for (auto& c : counts) c = rng_() % 5 == 0 ? rng_() % 40 : 0;
  const Patches p = random_patches(30, V - 1, rng_);
  const std::size_t n = p.offsets.size() - 1;
  std::vector<SparseQuery> queries(n);
  for (std::size_t q = 0; q < n; ++q)
    queries[q] = {p.bins.data() + p.offsets[q], p.values.data() + p.offsets[q],
                  static_cast<int>(p.offsets[q + 1] - p.offsets[q])};
  std::vector<double> c(mpad), inv(mpad);
  for (int l = 0; l < mpad; ++l) {
    c[static_cast<std::size_t>(l)] = 1000.0 + static_cast<double>(rng_() % 5000);
    inv[static_cast<std::size_t>(l)] = 1.0 / (1.0 + static_cast<double>(rng_() % 300));
  }
  const auto run = [&](const IsaKernels& kt) {
    std::vector<std::uint32_t> table(entries);
    kt.tables_from_counts(counts.data(), V, mpad, 0, 256, table.data());
    std::vector<std::uint64_t> self(mpad, 0);
    kt.self_sums(counts.data(), table.data(), V, mpad, 0, 256, self.data());
    const HikTableView view{table.data(), V, mpad};
    std::vector<std::uint64_t> out(self);
    std::vector<std::uint32_t> all(mpad), block(n * kBlock);
    for (const SparseQuery& q : queries) {
      kt.table_sums(q, view, all.data());
      out.insert(out.end(), all.begin(), all.end());
    }
    kt.table_sums_block(queries.data(), n, view, 2, block.data());
    out.insert(out.end(), block.begin(), block.end());
    std::vector<double> best(n);
    std::vector<int> index(n, -1);
    kt.nearest_table(queries.data(), n, view, c.data(), inv.data(), k, all.data(), best.data(), index.data());
    for (std::size_t q = 0; q < n; ++q) {
      out.push_back(static_cast<std::uint64_t>(index[q]));
      std::uint64_t bits;
      std::memcpy(&bits, &best[q], sizeof bits);
      out.push_back(bits);
    }
    out.insert(out.end(), table.begin(), table.end());
    return out;
  };
  const std::vector<std::uint64_t> expected = run(base());
  for (IsaLevel l : levels_) EXPECT_EQ(run(isa_kernels(l)), expected) << core::to_string(l);
}

TEST_F(IsaLevels, MinValueAndRunningSums) {
  for (int n : {1, 7, 8, 9, 208}) {
    std::vector<double> v(static_cast<std::size_t>(n));
    for (double& x : v) x = static_cast<double>(static_cast<int>(rng_() % 1000) - 500);
    for (IsaLevel l : levels_) EXPECT_EQ(isa_kernels(l).min_value(v.data(), n), base().min_value(v.data(), n));
  }
  const int mpad = 208;
  std::vector<std::vector<std::uint32_t>> rows(11, std::vector<std::uint32_t>(mpad));
  std::vector<const std::uint32_t*> plus, minus;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (auto& x : rows[r]) x = static_cast<std::uint32_t>(rng_());
    (r % 2 ? plus : minus).push_back(rows[r].data());
  }
  const auto run = [&](const IsaKernels& k) {
    std::vector<std::uint32_t> d(mpad, 7);
    const std::int32_t best = k.apply_updates(d.data(), plus.data(), static_cast<int>(plus.size()), minus.data(),
                                              static_cast<int>(minus.size()), mpad);
    int first = -1;
    const int count = k.count_at_most(reinterpret_cast<const std::int32_t*>(d.data()), mpad, best, best / 2 + 1000000,
                                      &first);
    d.push_back(static_cast<std::uint32_t>(best));
    d.push_back(static_cast<std::uint32_t>(count));
    d.push_back(static_cast<std::uint32_t>(first));
    return d;
  };
  const std::vector<std::uint32_t> expected = run(base());
  for (IsaLevel l : levels_) EXPECT_EQ(run(isa_kernels(l)), expected) << core::to_string(l);
}

TEST_F(IsaLevels, LinearModelLanes) {
  const std::size_t dims = 300;
  std::vector<float> weights(dims * kLinearLanes);
  std::normal_distribution<float> normal;
  for (float& w : weights) w = normal(rng_);
  for (std::size_t n : {0u, 1u, 3u, 4u, 7u, 64u, 203u}) {
    std::vector<std::uint32_t> index(n);
    std::vector<float> values(n);
    for (std::size_t k = 0; k < n; ++k) {
      index[k] = static_cast<std::uint32_t>(rng_() % dims);
      values[k] = std::abs(normal(rng_));
    }
    std::vector<double> delta(kLinearLanes);
    for (double& d : delta) d = normal(rng_);
    delta[3] = 0.0;  // a lane whose problem is not updated
    const auto run = [&](const IsaKernels& t) {
      std::vector<double> g(kLinearLanes);
      t.lanes_dot(index.data(), values.data(), n, weights.data(), g.data());
      std::vector<float> w = weights;
      t.lanes_add(index.data(), values.data(), n, delta.data(), w.data());
      return std::make_pair(g, w);
    };
    const auto expected = run(base());
    for (IsaLevel l : levels_) {
      const auto got = run(isa_kernels(l));
      EXPECT_TRUE(same_bits(got.first, expected.first)) << core::to_string(l) << " n " << n;
      EXPECT_TRUE(same_bits(got.second, expected.second)) << core::to_string(l) << " n " << n;
    }
  }
}

TEST(IsaSelection, ClampsAndWarns) {
  using core::select_isa_level;
  EXPECT_EQ(select_isa_level(nullptr, IsaLevel::avx2).level, IsaLevel::avx2);
  EXPECT_TRUE(select_isa_level(nullptr, IsaLevel::avx2).warning.empty());
  EXPECT_EQ(select_isa_level("", IsaLevel::avx512).level, IsaLevel::avx512);
  const core::IsaSelection above = select_isa_level("avx512", IsaLevel::avx2);
  EXPECT_EQ(above.level, IsaLevel::avx2);
  EXPECT_NE(above.warning.find("above what this CPU supports"), std::string::npos) << above.warning;
  const core::IsaSelection unknown = select_isa_level("avx3", IsaLevel::avx2);
  EXPECT_EQ(unknown.level, IsaLevel::avx2);
  EXPECT_NE(unknown.warning.find("not a level"), std::string::npos) << unknown.warning;
  if (core::isa_levels_compiled()) {
    const core::IsaSelection lower = select_isa_level("sse4", IsaLevel::avx512);
    EXPECT_EQ(lower.level, IsaLevel::sse4);
    EXPECT_TRUE(lower.warning.empty());
    EXPECT_EQ(select_isa_level("generic", IsaLevel::avx2).level, IsaLevel::sse4);
  }
  for (IsaLevel l : {IsaLevel::generic, IsaLevel::sse4, IsaLevel::avx2, IsaLevel::avx512})
    EXPECT_EQ(core::isa_level_from_string(core::to_string(l)), l);
}

// Under CENTRIST_ISA (the per-level runs of this suite, tests/kernels/CMakeLists.txt)
// the dispatch uses the level asked for, or says why not.
TEST(IsaSelection, ActiveLevelFollowsTheEnvironment) {
  const core::IsaSelection& s = core::isa_selection();
  EXPECT_EQ(isa_kernels().level, s.level);
  const char* env = std::getenv("CENTRIST_ISA");
  if (env == nullptr || *env == '\0') {
    EXPECT_EQ(s.level, core::cpu_isa_level());
    return;
  }
  const auto want = core::isa_level_from_string(env);
  ASSERT_TRUE(want.has_value()) << env;
  if (!core::isa_level_runs(*want)) GTEST_SKIP() << "this machine cannot run " << env << ": " << s.warning;
  EXPECT_EQ(s.level, *want);
  EXPECT_TRUE(s.warning.empty()) << s.warning;
}

}  // namespace
}  // namespace centrist::kernels::detail
