#include "kernels/hik_tables.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "kernels/argmin.hpp"
#include "kernels/sparse_dot.hpp"

namespace centrist::kernels {
namespace {

// A sparse integer vector over 256 bins.
struct Vec {
  std::vector<std::uint8_t> bins;
  std::vector<std::uint16_t> values;
  std::vector<std::uint16_t> dense = std::vector<std::uint16_t>(256, 0);
  int nnz() const { return static_cast<int>(bins.size()); }
};

Vec random_vec(std::mt19937& rng, int vmax) {
  Vec v;
  for (int b = static_cast<int>(rng() % 5); b < 256; b += 1 + static_cast<int>(rng() % 12)) {
    const auto x = static_cast<std::uint16_t>(1 + rng() % static_cast<unsigned>(vmax));
    v.bins.push_back(static_cast<std::uint8_t>(b));
    v.values.push_back(x);
    v.dense[static_cast<std::size_t>(b)] = x;
  }
  return v;
}

std::uint64_t hik(const Vec& a, const Vec& b) {
  std::uint64_t s = 0;
  for (int d = 0; d < 256; ++d) s += std::min(a.dense[static_cast<std::size_t>(d)], b.dense[static_cast<std::size_t>(d)]);
  return s;
}

class HikCountTablesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int i = 0; i < 120; ++i) {
      members_.push_back(random_vec(rng_, kVmax));
      group_.push_back(static_cast<int>(rng_() % kOutputs));
    }
    for (int i = 0; i < 25; ++i) queries_.push_back(random_vec(rng_, kVmax));
    tables_ = HikCountTables(kVmax + 1, kOutputs);
    for (std::size_t i = 0; i < members_.size(); ++i)
      tables_.add(members_[i].bins.data(), members_[i].values.data(), members_[i].nnz(), group_[i]);
    tables_.build();
  }
  // sum over the members of group m of k(q, x_i).
  std::uint64_t brute_sum(const Vec& q, int m) const {
    std::uint64_t a = 0;
    for (std::size_t i = 0; i < members_.size(); ++i)
      if (group_[i] == m) a += hik(q, members_[i]);
    return a;
  }
  static constexpr int kVmax = 20;
  static constexpr int kOutputs = 21;  // two blocks, the second partly padding
  std::mt19937 rng_{7};
  std::vector<Vec> members_, queries_;
  std::vector<int> group_;
  HikCountTables tables_;
};

TEST_F(HikCountTablesTest, EntriesAreSumsOfMinima) {
  EXPECT_EQ(tables_.padded_outputs(), 32);
  for (int m = 0; m < kOutputs; ++m) {
    for (int d : {0, 3, 100, 255}) {
      for (int v = 0; v <= kVmax; ++v) {
        std::uint64_t t = 0;
        for (std::size_t i = 0; i < members_.size(); ++i)
          if (group_[i] == m) t += std::min<int>(v, members_[i].dense[static_cast<std::size_t>(d)]);
        EXPECT_EQ(tables_.entry(d, v, m), t) << "bin " << d << " value " << v << " output " << m;
      }
    }
  }
}

TEST_F(HikCountTablesTest, QueriesAndSelfSumsEqualBruteForce) {
  std::vector<std::uint32_t> all(static_cast<std::size_t>(tables_.padded_outputs()));
  std::uint32_t block[HikCountTables::kBlock];
  for (const Vec& q : queries_) {
    tables_.sums(q.bins.data(), q.values.data(), q.nnz(), all.data());
    const SparseQuery sq{q.bins.data(), q.values.data(), q.nnz()};
    tables_.block_sums(&sq, 1, 1, block);
    for (int m = 0; m < tables_.padded_outputs(); ++m) {
      const std::uint64_t expected = m < kOutputs ? brute_sum(q, m) : 0;
      EXPECT_EQ(all[static_cast<std::size_t>(m)], expected) << "output " << m;
      EXPECT_EQ(tables_.sum(q.bins.data(), q.values.data(), q.nnz(), m), expected);
      if (m >= 16) {
        EXPECT_EQ(block[m - 16], expected);
      }
    }
  }
  for (int m = 0; m < kOutputs; ++m) {
    std::uint64_t b = 0;
    for (std::size_t i = 0; i < members_.size(); ++i)
      if (group_[i] == m) b += brute_sum(members_[i], m);
    EXPECT_EQ(tables_.self_sum(m), b) << "output " << m;
  }
}

TEST_F(HikCountTablesTest, NearestIsTheFirstSmallestScore) {
  std::vector<double> c(32, std::numeric_limits<double>::infinity()), inv(32, 1.0);
  std::vector<int> size(kOutputs, 0);
  for (int g : group_) ++size[static_cast<std::size_t>(g)];
  for (int m = 0; m < kOutputs; ++m) {
    if (size[static_cast<std::size_t>(m)] == 0) continue;
    const double n = size[static_cast<std::size_t>(m)];
    c[static_cast<std::size_t>(m)] = static_cast<double>(tables_.self_sum(m)) / n;
    inv[static_cast<std::size_t>(m)] = 1.0 / n;
  }
  std::vector<SparseQuery> queries;
  for (const Vec& q : queries_) queries.push_back({q.bins.data(), q.values.data(), q.nnz()});
  std::vector<double> best(queries_.size());
  std::vector<int> index(queries_.size());
  tables_.nearest(queries.data(), queries.size(), c.data(), inv.data(), best.data(), index.data());
  for (std::size_t qi = 0; qi < queries_.size(); ++qi) {
    std::vector<double> score(kOutputs);
    for (int m = 0; m < kOutputs; ++m)
      score[static_cast<std::size_t>(m)] =
          (c[static_cast<std::size_t>(m)] - 2.0 * static_cast<double>(brute_sum(queries_[qi], m))) *
          inv[static_cast<std::size_t>(m)];
    EXPECT_EQ(index[qi], argmin(score.data(), kOutputs)) << "query " << qi;
    EXPECT_EQ(best[qi], score[static_cast<std::size_t>(index[qi])]);
  }
}

TEST_F(HikCountTablesTest, RemoveUndoesAdd) {
  const Vec& x = members_[0];
  const std::uint32_t before = tables_.entry(x.bins[0], x.values[0], 3);
  tables_.add(x.bins.data(), x.values.data(), x.nnz(), 3);
  tables_.remove(x.bins.data(), x.values.data(), x.nnz(), 3);
  tables_.build();
  EXPECT_EQ(tables_.entry(x.bins[0], x.values[0], 3), before);
  tables_.drop_counts();
  EXPECT_THROW(tables_.build(), std::logic_error);
  EXPECT_THROW(HikCountTables(0, 3), std::invalid_argument);
}

// The sparse value counts of each group, sorted by (bin, value), as a stored
// codebook holds them.
struct SparseCounts {
  std::vector<std::uint64_t> offsets{0};
  std::vector<std::uint8_t> bins;
  std::vector<std::uint16_t> values;
  std::vector<std::uint32_t> counts;
};

TEST_F(HikCountTablesTest, SparseCountsGiveTheSameTablesAsAddAndBuild) {
  SparseCounts s;
  for (int m = 0; m < kOutputs; ++m) {
    std::vector<std::uint32_t> keys;
    for (std::size_t i = 0; i < members_.size(); ++i)
      if (group_[i] == m)
        for (int t = 0; t < members_[i].nnz(); ++t)
          keys.push_back(static_cast<std::uint32_t>(members_[i].bins[t]) << 16 | members_[i].values[t]);
    std::sort(keys.begin(), keys.end());
    for (std::size_t a = 0; a < keys.size();) {
      std::size_t b = a;
      while (b < keys.size() && keys[b] == keys[a]) ++b;
      s.bins.push_back(static_cast<std::uint8_t>(keys[a] >> 16));
      s.values.push_back(static_cast<std::uint16_t>(keys[a] & 0xFFFF));
      s.counts.push_back(static_cast<std::uint32_t>(b - a));
      a = b;
    }
    s.offsets.push_back(s.bins.size());
  }
  const HikCountTables sparse = HikCountTables::from_sparse_counts(kVmax + 1, kOutputs, s.offsets.data(), s.bins.data(),
                                                                   s.values.data(), s.counts.data());
  ASSERT_EQ(sparse.padded_outputs(), tables_.padded_outputs());
  for (int d = 0; d < 256; ++d)
    for (int v = 0; v <= kVmax; ++v)
      for (int m = 0; m < sparse.padded_outputs(); ++m)
        ASSERT_EQ(sparse.entry(d, v, m), tables_.entry(d, v, m)) << "bin " << d << " value " << v << " output " << m;
  for (int m = 0; m < sparse.padded_outputs(); ++m) EXPECT_EQ(sparse.self_sum(m), tables_.self_sum(m)) << "output " << m;

  // A corrupt codebook: entries out of bin order, or a value beyond the tables.
  SparseCounts unsorted = s;
  std::swap(unsorted.bins[0], unsorted.bins[s.offsets[1] - 1]);
  EXPECT_THROW(HikCountTables::from_sparse_counts(kVmax + 1, kOutputs, unsorted.offsets.data(), unsorted.bins.data(),
                                                  unsorted.values.data(), unsorted.counts.data()),
               std::invalid_argument);
  EXPECT_THROW(HikCountTables::from_sparse_counts(kVmax, kOutputs, s.offsets.data(), s.bins.data(), s.values.data(),
                                                  s.counts.data()),
               std::invalid_argument);
}

TEST(SparseDot, EqualsDenseProducts) {
  std::mt19937 rng(3);
  const int k = 37, mpad = 48;
  std::vector<float> table(256 * mpad, 0.0f);
  for (int d = 0; d < 256; ++d)
    for (int m = 0; m < k; ++m) table[static_cast<std::size_t>(d * mpad + m)] = static_cast<float>(rng() % 1000);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec q = random_vec(rng, 128);
    std::vector<float> out(mpad), block(16);
    sparse_dot(q.bins.data(), q.values.data(), q.nnz(), table.data(), mpad, out.data());
    sparse_dot_block(q.bins.data(), q.values.data(), q.nnz(), table.data(), mpad, 2, block.data());
    std::vector<double> norms(k), score(k);
    for (int m = 0; m < mpad; ++m) {
      double s = 0;
      for (int d = 0; d < 256; ++d) s += static_cast<double>(q.dense[static_cast<std::size_t>(d)]) * table[static_cast<std::size_t>(d * mpad + m)];
      EXPECT_EQ(out[static_cast<std::size_t>(m)], static_cast<float>(s)) << "output " << m;
      if (m >= 32) {
        EXPECT_EQ(block[static_cast<std::size_t>(m - 32)], static_cast<float>(s));
      }
      if (m < k) {
        norms[static_cast<std::size_t>(m)] = static_cast<double>(rng() % 1000000);
        score[static_cast<std::size_t>(m)] = norms[static_cast<std::size_t>(m)] - 2.0 * s;
      }
    }
    const std::vector<float> rounded(norms.begin(), norms.end());
    double best = 0;
    EXPECT_EQ(nearest_scaled(out.data(), norms.data(), rounded.data(), 2.0, k, &best), argmin(score.data(), k));
  }
}

}  // namespace
}  // namespace centrist::kernels
