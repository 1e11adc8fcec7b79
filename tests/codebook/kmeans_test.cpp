#include "codebook/kmeans.hpp"

#include <map>
#include <set>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "codebook_test_data.hpp"
#include "core/model_file.hpp"
#include "kernels/argmin.hpp"
#include "kernels/hik_tables.hpp"
#include "support/thread_ranks.hpp"

namespace centrist::codebook {
namespace {

KMeansParams params_for(CodebookKernel kernel, int k, std::uint64_t seed) {
  KMeansParams p;
  p.kernel = kernel;
  p.k = k;
  p.seed = seed;
  p.tolerance = 0.0;  // run to a fixed point
  return p;
}

class KMeansBothKernels : public ::testing::TestWithParam<CodebookKernel> {};

// The partition found equals the true one up to a relabelling.
TEST_P(KMeansBothKernels, RecoversWellSeparatedClusters) {
  std::vector<int> truth;
  const PatchSet data = testdata::separated_clusters(6, 40, 11, truth);
  const KMeansResult r = kmeans(data, params_for(GetParam(), 6, 3), PatchParams{});
  ASSERT_EQ(r.labels.size(), data.size());
  std::map<int, int> to_label;
  std::set<int> used;
  for (std::size_t i = 0; i < data.size(); ++i) {
    auto [it, fresh] = to_label.emplace(truth[i], r.labels[i]);
    if (fresh) {
      EXPECT_TRUE(used.insert(r.labels[i]).second) << "two true clusters merged";
    }
    EXPECT_EQ(it->second, r.labels[i]) << "point " << i << " split from its cluster";
  }
  EXPECT_EQ(used.size(), 6u);
  EXPECT_TRUE(r.converged);
  // The codebook assigns every training point to its cluster.
  std::vector<int> words;
  r.codebook.assign(data, words);
  EXPECT_EQ(words, r.labels);
}

TEST_P(KMeansBothKernels, AcceleratedEqualsPlainLloyd) {
  const PatchSet data = testdata::scene_patches(4000, 5);
  for (std::uint64_t seed : {1u, 2u}) {
    KMeansParams p = params_for(GetParam(), 64, seed);
    p.max_iterations = 40;
    const KMeansResult fast = kmeans(data, p, PatchParams{});
    p.accelerated = false;
    const KMeansResult plain = kmeans(data, p, PatchParams{});
    ASSERT_EQ(fast.iterations(), plain.iterations());
    EXPECT_EQ(fast.labels, plain.labels);
    EXPECT_EQ(fast.codebook.centres(), plain.codebook.centres());
    EXPECT_EQ(fast.codebook.quantised_centres(), plain.codebook.quantised_centres());
    for (int t = 0; t < fast.iterations(); ++t) {
      EXPECT_EQ(fast.history[static_cast<std::size_t>(t)].objective, plain.history[static_cast<std::size_t>(t)].objective);
      EXPECT_EQ(fast.history[static_cast<std::size_t>(t)].changed, plain.history[static_cast<std::size_t>(t)].changed);
    }
    // The bounds must actually prune, or the test proves nothing.
    double fast_work = 0, plain_work = 0;
    for (const auto& it : fast.history) fast_work += it.distance_fraction;
    for (const auto& it : plain.history) plain_work += it.distance_fraction;
    EXPECT_LT(fast_work, 0.8 * plain_work);
  }
}

TEST_P(KMeansBothKernels, ObjectiveNeverIncreases) {
  const PatchSet data = testdata::scene_patches(2500, 9);
  for (std::uint64_t seed : {4u, 5u, 6u}) {
    KMeansParams p = params_for(GetParam(), 16, seed);
    const KMeansResult r = kmeans(data, p, PatchParams{});
    ASSERT_GE(r.iterations(), 2);
    for (std::size_t t = 1; t < r.history.size(); ++t) {
      // Euclidean objectives are exact; HIK ones carry double rounding.
      const double slack = GetParam() == CodebookKernel::hik ? 1e-12 * r.history[t - 1].objective : 0.0;
      EXPECT_LE(r.history[t].objective, r.history[t - 1].objective + slack) << "iteration " << t + 1;
    }
  }
}

TEST_P(KMeansBothKernels, ThreadCountGivesBitIdenticalCodebooks) {
  const PatchSet data = testdata::scene_patches(4000, 13);
  KMeansParams p = params_for(GetParam(), 20, 8);
  p.max_iterations = 15;
  std::string reference;
  std::vector<int> reference_labels;
  for (int threads : {1, 2, 4}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    const KMeansResult r = kmeans(data, p, PatchParams{});
    const std::string bytes = core::serialize_to_string(r.codebook);
    if (reference.empty()) {
      reference = bytes;
      reference_labels = r.labels;
    } else {
      EXPECT_EQ(bytes, reference) << threads << " threads";
      EXPECT_EQ(r.labels, reference_labels) << threads << " threads";
    }
  }
}

TEST_P(KMeansBothKernels, EmptyClustersAreRepaired) {
  // Seeds that are duplicates: one of each pair of clusters empties at once.
  std::vector<int> truth;
  PatchSet data = testdata::separated_clusters(3, 30, 21, truth);
  KMeansParams p = params_for(GetParam(), 4, 1);
  // Seeds 0 and its exact duplicate tie for every point; ties go to the
  // lower index, so the duplicate's cluster is empty after the first step.
  std::uint16_t row[kPatchDims];
  data.dense_row(0, row);
  data.push_back_dense(row);
  const std::size_t dup = data.size() - 1;
  const KMeansResult r = kmeans(data, p, PatchParams{}, no_progress(), {0, dup, 1, 2});
  std::vector<int> sizes(4, 0);
  for (int l : r.labels) ++sizes[static_cast<std::size_t>(l)];
  for (int s : sizes) EXPECT_GT(s, 0);
}

// k-means over 1-3 ranks (threads standing for MPI processes): each rank
// ends with the labels, history and codebook bytes of one process.
void expect_ranks_agree(const PatchSet& data, const KMeansParams& p, const std::vector<std::size_t>& seeds) {
  const KMeansResult one = kmeans(data, p, PatchParams{}, no_progress(), seeds);
  const std::string one_bytes = core::serialize_to_string(one.codebook);
  for (int ranks : {2, 3}) {
    std::vector<KMeansResult> results(static_cast<std::size_t>(ranks));
    testing::run_on_ranks(ranks, [&](core::Collective& world) {
      results[static_cast<std::size_t>(world.rank())] = kmeans(data, p, PatchParams{}, no_progress(), seeds, world);
    });
    for (int r = 0; r < ranks; ++r) {
      const KMeansResult& got = results[static_cast<std::size_t>(r)];
      SCOPED_TRACE("rank " + std::to_string(r) + " of " + std::to_string(ranks));
      EXPECT_EQ(got.labels, one.labels);
      EXPECT_EQ(core::serialize_to_string(got.codebook), one_bytes);
      ASSERT_EQ(got.history.size(), one.history.size());
      for (std::size_t t = 0; t < one.history.size(); ++t) {
        EXPECT_EQ(got.history[t].objective, one.history[t].objective) << "iteration " << t + 1;
        EXPECT_EQ(got.history[t].changed, one.history[t].changed) << "iteration " << t + 1;
        EXPECT_EQ(got.history[t].distance_fraction, one.history[t].distance_fraction) << "iteration " << t + 1;
      }
    }
  }
}

TEST_P(KMeansBothKernels, RanksGiveTheResultOfOneProcess) {
  KMeansParams p = params_for(GetParam(), 40, 3);
  p.max_iterations = 12;
  expect_ranks_agree(testdata::scene_patches(3000, 17), p, {});
}

TEST_P(KMeansBothKernels, RanksRepairEmptyClustersAsOneProcess) {
  // As EmptyClustersAreRepaired: the duplicate seed's cluster empties in the
  // first step, and the point that refills it lies in some rank's block.
  std::vector<int> truth;
  PatchSet data = testdata::separated_clusters(3, 30, 21, truth);
  std::uint16_t row[kPatchDims];
  data.dense_row(0, row);
  data.push_back_dense(row);
  expect_ranks_agree(data, params_for(GetParam(), 4, 1), {0, data.size() - 1, 1, 2});
}

INSTANTIATE_TEST_SUITE_P(Kernels, KMeansBothKernels,
                         ::testing::Values(CodebookKernel::euclidean, CodebookKernel::hik),
                         [](const auto& info) { return to_string(info.param); });

// ---- HIK against a brute-force kernel-space computation --------------------

std::uint64_t hik(const PatchSet& s, std::size_t i, std::size_t j) {
  std::uint16_t a[kPatchDims], b[kPatchDims];
  s.dense_row(i, a);
  s.dense_row(j, b);
  std::uint64_t sum = 0;
  for (int d = 0; d < kPatchDims; ++d) sum += std::min(a[d], b[d]);
  return sum;
}

TEST(HikKMeans, AssignmentsEqualBruteForceKernelSpace) {
  const PatchSet data = testdata::scene_patches(700, 17);
  KMeansParams p = params_for(CodebookKernel::hik, 7, 2);
  const KMeansResult r = kmeans(data, p, PatchParams{});
  ASSERT_TRUE(r.converged);
  const std::size_t n = data.size();
  std::vector<std::vector<std::size_t>> members(7);
  for (std::size_t i = 0; i < n; ++i) members[static_cast<std::size_t>(r.labels[i])].push_back(i);
  std::vector<double> c(7), inv(7);
  double within = 0, total = 0;
  for (std::size_t j = 0; j < 7; ++j) {
    std::uint64_t b = 0;
    for (std::size_t x : members[j])
      for (std::size_t y : members[j]) b += hik(data, x, y);
    c[j] = static_cast<double>(b) / static_cast<double>(members[j].size());
    inv[j] = 1.0 / static_cast<double>(members[j].size());
    within += c[j];
  }
  std::vector<double> dist(7);
  for (std::size_t i = 0; i < n; ++i) {
    const double kxx = static_cast<double>(hik(data, i, i));
    total += kxx;
    for (std::size_t j = 0; j < 7; ++j) {
      std::uint64_t a = 0;
      for (std::size_t y : members[j]) a += hik(data, i, y);
      dist[j] = kernels::hik_distance2(kxx, static_cast<double>(a), c[j], inv[j]);
    }
    const int best = kernels::argmin(dist.data(), 7);
    // Converged: the k-means labels are the nearest implicit centres...
    EXPECT_EQ(r.labels[i], best) << "point " << i;
    // ... and the codebook computes the very same distances.
    std::vector<double> cb(7);
    r.codebook.distances(data.bins(i), data.values(i), data.nnz(i), cb.data());
    for (std::size_t j = 0; j < 7; ++j) EXPECT_EQ(cb[j], dist[j]) << "point " << i << " codeword " << j;
    EXPECT_EQ(r.codebook.nearest(data.bins(i), data.values(i), data.nnz(i)), best);
  }
  EXPECT_NEAR(r.objective(), (total - within) / static_cast<double>(n), 1e-9 * r.objective());
}

TEST(EuclideanKMeans, ObjectiveMatchesDirectComputation) {
  const PatchSet data = testdata::scene_patches(800, 23);
  const KMeansResult r = kmeans(data, params_for(CodebookKernel::euclidean, 9, 4), PatchParams{});
  const auto& centres = r.codebook.centres();
  double sum = 0;
  std::uint16_t x[kPatchDims];
  for (std::size_t i = 0; i < data.size(); ++i) {
    data.dense_row(i, x);
    const float* c = centres.data() + static_cast<std::size_t>(r.labels[i]) * kPatchDims;
    for (int d = 0; d < kPatchDims; ++d) sum += (x[d] - double(c[d])) * (x[d] - double(c[d]));
  }
  EXPECT_NEAR(r.objective(), sum / static_cast<double>(data.size()), 1e-9 * r.objective());
  EXPECT_GE(r.codebook.frac_bits(), 5);
}

TEST(KMeans, SeedsAreDistinctAndDeterministic) {
  const PatchSet data = testdata::scene_patches(1500, 29);
  const auto a = kmeanspp_seeds(data, 30, CodebookKernel::euclidean, 77);
  const auto b = kmeanspp_seeds(data, 30, CodebookKernel::euclidean, 77);
  const auto c = kmeanspp_seeds(data, 30, CodebookKernel::euclidean, 78);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_EQ(std::set<std::size_t>(a.begin(), a.end()).size(), 30u);
}

TEST(KMeans, RejectsBadInput) {
  const PatchSet data = testdata::scene_patches(50, 31);
  KMeansParams p;
  p.k = 100;
  EXPECT_THROW(kmeans(data, p, PatchParams{}), std::invalid_argument);
  p.k = 0;
  EXPECT_THROW(kmeans(data, p, PatchParams{}), std::invalid_argument);
  p.k = 3;
  EXPECT_THROW(kmeans(data, p, PatchParams{}, no_progress(), {0, 1}), std::invalid_argument);
  EXPECT_THROW(kmeans(data, p, PatchParams{}, no_progress(), {0, 1, 9999}), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::codebook
