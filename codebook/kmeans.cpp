#include "codebook/kmeans.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "codebook/kmeans_spaces.hpp"
#include "core/random.hpp"

namespace centrist::codebook {

void KMeansParams::validate() const {
  if (k < 1) throw std::invalid_argument("KMeansParams: k must be >= 1, got " + std::to_string(k));
  if (max_iterations < 1)
    throw std::invalid_argument("KMeansParams: max_iterations must be >= 1, got " + std::to_string(max_iterations));
  if (!(tolerance >= 0.0)) throw std::invalid_argument("KMeansParams: tolerance must be >= 0");
}

namespace {

using detail::first_equal;
using detail::kLanes;
using detail::min_value;
using detail::SlotLayout;

constexpr std::size_t kGrain = 512;

template <typename Body>
void parallel_blocks(std::size_t n, const Body& body) {
  if (n <= 2 * kGrain) {
    body(std::size_t{0}, n);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kGrain),
                    [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
}

// Exact squared distance between a sparse patch and a dense one (integers).
std::uint64_t seed_distance(const PatchSet& data, std::size_t i, const std::uint16_t* c, std::uint64_t cc,
                            CodebookKernel kernel) {
  const std::uint8_t* b = data.bins(i);
  const std::uint16_t* v = data.values(i);
  const int z = data.nnz(i);
  if (kernel == CodebookKernel::euclidean) {
    std::int64_t xx = 0, xc = 0;
    for (int t = 0; t < z; ++t) {
      xx += static_cast<std::int64_t>(v[t]) * v[t];
      xc += static_cast<std::int64_t>(v[t]) * c[b[t]];
    }
    return static_cast<std::uint64_t>(xx + static_cast<std::int64_t>(cc) - 2 * xc);
  }
  std::uint64_t kxx = 0, kxc = 0;
  for (int t = 0; t < z; ++t) {
    kxx += v[t];
    kxc += std::min(v[t], c[b[t]]);
  }
  return kxx + cc - 2 * kxc;
}

std::string format_iteration(const KMeansIteration& it) {
  char line[160];
  std::snprintf(line, sizeof line, "iteration %3d: objective %.6g, %zu changed, %.1f%% of distances, %.3f s",
                it.iteration, it.objective, it.changed, 100.0 * it.distance_fraction, it.seconds);
  return line;
}

// Bounds kept per point (Yinyang k-means, Ding et al. ICML 2015, with the
// groups being the SIMD blocks of 16 centres): an upper bound on the
// distance to the assigned centre and, for each group, a lower bound on the
// distance to its centres (other than the assigned one). All bounds are in
// distance units (square roots), rounded outwards, with a margin eps2 on
// squared distances for the HIK rounding error: a point or group is skipped
// only when the exact computation would certainly give the same label.
inline double round_up(double x) { return x * (1.0 + 0x1.0p-50); }
inline float round_down_float(double x) { return static_cast<float>(x * (1.0 - 0x1.0p-22)); }

template <typename Space>
KMeansResult run(const PatchSet& data, const KMeansParams& params, Space& space, Progress& progress) {
  const std::size_t n = data.size();
  const int K = params.k;
  const auto KK = static_cast<std::size_t>(K);
  const SlotLayout& layout = space.layout();
  const int G = layout.groups;
  const auto GG = static_cast<std::size_t>(G);
  KMeansResult result;
  result.labels.assign(n, -1);
  std::vector<int>& label = result.labels;
  std::vector<int> next(n, -1);
  const bool bounds = params.accelerated;
  std::vector<double> upper(bounds ? n : 0, std::numeric_limits<double>::infinity());
  std::vector<float> lower(bounds ? n * GG : 0, 0.0f);
  std::vector<std::uint8_t> fresh(n, 1);  // bounds unknown: compute everything
  std::vector<double> movement(KK, 0.0), group_move(GG, 0.0);
  const double eps2 = space.eps2();
  const double inf = std::numeric_limits<double>::infinity();

  ProgressTask task(progress, params.kernel == CodebookKernel::hik ? "k-means (hik)" : "k-means (euclidean)",
                    static_cast<std::size_t>(params.max_iterations));
  for (int iteration = 1; iteration <= params.max_iterations; ++iteration) {
    const auto start = std::chrono::steady_clock::now();
    std::atomic<std::uint64_t> evaluations{0};

    // Assignment step: every point independently (thread-count independent).
    parallel_blocks(n, [&](std::size_t begin, std::size_t end) {
      auto scratch = space.scratch();
      std::vector<double> dist(static_cast<std::size_t>(layout.kpad));  // squared distances by slot
      std::vector<double> gmin(GG);
      std::vector<std::uint8_t> computed(GG);
      std::uint64_t evals = 0;
      for (std::size_t i = begin; i < end; ++i) {
        const int a = label[i];
        float* lb = bounds ? lower.data() + i * GG : nullptr;
        // The best centre found and its squared distance.
        int best = -1;
        double best_d2 = inf, d2a = inf;
        // Looks at group g's computed distances.
        auto consider = [&](int g) {
          const double* d = dist.data() + static_cast<std::size_t>(g) * kLanes;
          const double m = min_value(d, kLanes);
          gmin[static_cast<std::size_t>(g)] = m;
          if (m > best_d2) return;
          // Slots of a group hold ascending centre indices: the first equal is the lowest.
          const int j = layout.centre_of_slot[static_cast<std::size_t>(g * kLanes + first_equal(d, kLanes, m))];
          if (m < best_d2 || j < best) {
            best_d2 = m;
            best = j;
          }
        };
        auto compute_all = [&] {
          space.all(i, scratch, dist.data());
          evals += KK;
          std::fill(computed.begin(), computed.end(), 1);
          for (int g = 0; g < G; ++g) consider(g);
        };
        if (!bounds || fresh[i]) {
          compute_all();
        } else {
          // Global filter.
          double u = round_up(upper[i] + movement[static_cast<std::size_t>(a)]);
          double glb = inf;
          for (std::size_t g = 0; g < GG; ++g) {
            lb[g] = round_down_float(static_cast<double>(lb[g]) - group_move[g]);
            glb = std::min(glb, static_cast<double>(lb[g]));
          }
          if (u < glb) {
            upper[i] = u;
            next[i] = a;
            continue;
          }
          d2a = space.one(i, a);
          ++evals;
          u = round_up(std::sqrt(d2a + eps2));
          upper[i] = u;
          if (u < glb) {
            next[i] = a;
            continue;
          }
          // Group filter: groups whose bound exceeds the best distance so far
          // are skipped. When most groups must be looked at, one pass over all
          // centres is cheaper (its loop is blocked 4 groups at a time).
          int open = 0;
          for (std::size_t g = 0; g < GG; ++g) open += static_cast<double>(lb[g]) <= u;
          best = a;
          best_d2 = d2a;
          double best_u = u;
          std::fill(computed.begin(), computed.end(), 0);
          if (2 * open > G) {
            best = -1;
            best_d2 = inf;
            compute_all();
          } else {
            for (int g = 0; g < G; ++g) {
              const auto gi = static_cast<std::size_t>(g);
              if (static_cast<double>(lb[gi]) > best_u) continue;
              space.group(i, g, dist.data() + gi * kLanes);
              evals += kLanes;
              computed[gi] = 1;
              const double before = best_d2;
              consider(g);
              if (best_d2 < before) best_u = round_up(std::sqrt(best_d2 + eps2));
            }
          }
          // The old centre now counts in its group's bound.
          if (best != a) {
            const auto ga = static_cast<std::size_t>(layout.group_of(a));
            if (!computed[ga]) lb[ga] = std::min(lb[ga], round_down_float(std::sqrt(std::max(0.0, d2a - eps2))));
          }
        }
        next[i] = best;
        if (bounds) {
          fresh[i] = 0;
          upper[i] = round_up(std::sqrt(best_d2 + eps2));
          for (std::size_t g = 0; g < GG; ++g) {
            if (!computed[g]) continue;
            double m = gmin[g];
            if (static_cast<int>(g) == layout.group_of(best)) {
              // The best centre's group: the smallest distance of the others.
              const double* d = dist.data() + g * kLanes;
              const int slot = layout.slot_of[static_cast<std::size_t>(best)] - static_cast<int>(g) * kLanes;
              const double left = slot > 0 ? min_value(d, slot) : inf;
              const double right = slot + 1 < kLanes ? min_value(d + slot + 1, kLanes - slot - 1) : inf;
              m = std::min(left, right);
            }
            lb[g] = m == inf ? std::numeric_limits<float>::infinity() : round_down_float(std::sqrt(std::max(0.0, m - eps2)));
          }
        }
      }
      evaluations += evals;
    });

    // Apply the changes (integer statistics: the order does not matter).
    std::size_t changed = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (next[i] == label[i]) continue;
      space.move({i, label[i], next[i]});
      label[i] = next[i];
      ++changed;
    }

    // Empty clusters take the points farthest from their (current) centres.
    bool any_empty = false;
    for (int j = 0; j < K; ++j) any_empty |= space.size(j) == 0;
    if (any_empty) {
      std::vector<double> far(n);
      parallel_blocks(n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) far[i] = space.one(i, label[i]);
      });
      for (int j = 0; j < K; ++j) {
        if (space.size(j) != 0) continue;
        std::size_t pick = n;
        double pick_d = -1.0;
        for (std::size_t i = 0; i < n; ++i) {
          if (far[i] > pick_d && space.size(label[i]) > 1) {
            pick_d = far[i];
            pick = i;
          }
        }
        if (pick == n) throw std::invalid_argument("kmeans: fewer distinct patches than clusters");
        space.move({pick, label[pick], j});
        label[pick] = j;
        far[pick] = -1.0;
        fresh[pick] = 1;
        ++changed;
      }
    }

    // Update step.
    space.update(movement);
    for (int g = 0; g < G; ++g) {
      double m = 0;
      for (int t = 0; t < kLanes; ++t) {
        const int j = layout.centre_of_slot[static_cast<std::size_t>(g * kLanes + t)];
        if (j >= 0) m = std::max(m, movement[static_cast<std::size_t>(j)]);
      }
      group_move[static_cast<std::size_t>(g)] = m;
    }

    KMeansIteration it;
    it.iteration = iteration;
    it.objective = space.objective();
    it.changed = changed;
    it.distance_fraction = static_cast<double>(evaluations.load()) / (static_cast<double>(n) * K);
    it.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double previous = result.history.empty() ? std::numeric_limits<double>::infinity() : result.history.back().objective;
    result.history.push_back(it);
    task.note(format_iteration(it));
    task.advance();
    if (iteration > 1 && (changed == 0 || previous - it.objective <= params.tolerance * previous)) {
      result.converged = true;
      break;
    }
  }
  char summary[128];
  std::snprintf(summary, sizeof summary, "%d iterations, objective %.6g%s", result.iterations(), result.objective(),
                result.converged ? "" : " (iteration cap reached)");
  task.set_summary(summary);
  return result;
}

}  // namespace

std::vector<std::size_t> kmeanspp_seeds(const PatchSet& data, int k, CodebookKernel kernel, std::uint64_t seed,
                                        std::size_t init_sample, Progress& progress) {
  const std::size_t n = data.size();
  if (k < 1) throw std::invalid_argument("kmeanspp_seeds: k must be >= 1");
  if (n < static_cast<std::size_t>(k))
    throw std::invalid_argument("kmeanspp_seeds: " + std::to_string(n) + " patches cannot make " + std::to_string(k) +
                                " clusters");
  std::size_t m = init_sample == 0 ? std::min(n, static_cast<std::size_t>(k) * 50) : std::min(n, init_sample);
  m = std::max(m, static_cast<std::size_t>(k));
  core::Rng rng(core::derive_seed(seed, 0x6b6d2b2b));  // "km++"
  // Uniform subsample by a partial Fisher-Yates shuffle, in ascending order.
  std::vector<std::size_t> pool(n);
  for (std::size_t i = 0; i < n; ++i) pool[i] = i;
  for (std::size_t i = 0; i < m; ++i) std::swap(pool[i], pool[i + rng.below(n - i)]);
  pool.resize(m);
  std::sort(pool.begin(), pool.end());

  // The subsample as dense rows: each step's distances are then plain
  // vectorised loops over 256 values (exact integers).
  const bool dense = data.max_value() <= 2048;
  std::vector<std::uint16_t> rows(dense ? m * kPatchDims : 0);
  std::vector<std::uint64_t> self(m);
  for (std::size_t p = 0; p < m; ++p) {
    if (dense) data.dense_row(pool[p], rows.data() + p * kPatchDims);
    const std::uint16_t* v = data.values(pool[p]);
    for (int t = 0; t < data.nnz(pool[p]); ++t)
      self[p] += kernel == CodebookKernel::euclidean ? static_cast<std::uint64_t>(v[t]) * v[t] : v[t];
  }
  std::vector<std::uint64_t> best(m, std::numeric_limits<std::uint64_t>::max());
  std::vector<bool> taken(m, false);
  std::vector<std::size_t> seeds;
  seeds.reserve(static_cast<std::size_t>(k));
  std::vector<std::uint16_t> c(kPatchDims);
  ProgressTask task(progress, "k-means++ seeding", static_cast<std::size_t>(k));
  std::size_t pick = rng.below(m);
  for (int s = 0; s < k; ++s) {
    taken[pick] = true;
    seeds.push_back(pool[pick]);
    task.advance();
    if (s + 1 == k) break;
    data.dense_row(pool[pick], c.data());
    const std::uint64_t cc = self[pick];
    parallel_blocks(m, [&](std::size_t begin, std::size_t end) {
      for (std::size_t p = begin; p < end; ++p) {
        std::uint64_t d2;
        if (!dense) {
          d2 = seed_distance(data, pool[p], c.data(), cc, kernel);
        } else if (kernel == CodebookKernel::euclidean) {
          d2 = self[p] + cc - 2 * static_cast<std::uint64_t>(detail::dense_dot_u16(rows.data() + p * kPatchDims, c.data()));
        } else {
          d2 = self[p] + cc - 2 * static_cast<std::uint64_t>(detail::dense_min_sum_u16(rows.data() + p * kPatchDims, c.data()));
        }
        best[p] = std::min(best[p], d2);
      }
    });
    std::uint64_t total = 0;
    for (std::size_t p = 0; p < m; ++p)
      if (!taken[p]) total += best[p];
    if (total == 0) {  // every remaining point duplicates a seed
      pick = static_cast<std::size_t>(std::find(taken.begin(), taken.end(), false) - taken.begin());
      continue;
    }
    std::uint64_t r = rng.below(total);
    for (pick = 0; pick < m; ++pick) {
      if (taken[pick]) continue;
      if (r < best[pick]) break;
      r -= best[pick];
    }
  }
  return seeds;
}

KMeansResult kmeans(const PatchSet& data, const KMeansParams& params, const PatchParams& patch_params,
                    Progress& progress, const std::vector<std::size_t>& seeds) {
  params.validate();
  patch_params.validate();
  if (data.size() < static_cast<std::size_t>(params.k))
    throw std::invalid_argument("kmeans: " + std::to_string(data.size()) + " patches cannot make " +
                                std::to_string(params.k) + " clusters");
  std::vector<std::size_t> init = seeds;
  if (init.empty()) {
    init = kmeanspp_seeds(data, params.k, params.kernel, params.seed, params.init_sample, progress);
  } else {
    if (init.size() != static_cast<std::size_t>(params.k)) throw std::invalid_argument("kmeans: need exactly k seeds");
    for (std::size_t s : init)
      if (s >= data.size()) throw std::invalid_argument("kmeans: seed index out of range");
  }
  KMeansResult result;
  if (params.kernel == CodebookKernel::euclidean) {
    detail::EuclideanSpace space(data, params.k, init);
    result = run(data, params, space, progress);
    result.codebook = space.make_codebook(patch_params);
  } else {
    detail::HikSpace space(data, params.k, init);
    result = run(data, params, space, progress);
    result.codebook = space.make_codebook(patch_params, result.labels);
  }
  result.seeds = std::move(init);
  TrainingInfo info;
  info.seed = params.seed;
  info.patches = data.size();
  info.iterations = result.iterations();
  info.objective = result.objective();
  info.converged = result.converged;
  result.codebook.set_training_info(info);
  return result;
}

}  // namespace centrist::codebook
