#include "codebook/kmeans.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "codebook/kmeans_lloyd.hpp"
#include "codebook/kmeans_spaces.hpp"
#include "codebook/parallel_blocks.hpp"
#include "core/random.hpp"
#include "kernels/kernel_functions.hpp"

namespace centrist::codebook {

void KMeansParams::validate() const {
  if (k < 1) throw std::invalid_argument("KMeansParams: k must be >= 1, got " + std::to_string(k));
  if (max_iterations < 1)
    throw std::invalid_argument("KMeansParams: max_iterations must be >= 1, got " + std::to_string(max_iterations));
  if (!(tolerance >= 0.0)) throw std::invalid_argument("KMeansParams: tolerance must be >= 0");
}

namespace {

using detail::parallel_blocks;

constexpr std::size_t kGrain = 512;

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
    parallel_blocks(m, kGrain, [&](std::size_t begin, std::size_t end) {
      for (std::size_t p = begin; p < end; ++p) {
        std::uint64_t d2;
        if (!dense) {
          d2 = seed_distance(data, pool[p], c.data(), cc, kernel);
        } else if (kernel == CodebookKernel::euclidean) {
          d2 = self[p] + cc - 2 * static_cast<std::uint64_t>(kernels::dot_u16(rows.data() + p * kPatchDims, c.data(), kPatchDims));
        } else {
          d2 = self[p] + cc - 2 * static_cast<std::uint64_t>(kernels::hik_u16(rows.data() + p * kPatchDims, c.data(), kPatchDims));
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
                    Progress& progress, const std::vector<std::size_t>& seeds, core::Collective& world) {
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
    result = detail::lloyd(data, params, space, progress, world);
    result.codebook = space.make_codebook(patch_params);
  } else {
    detail::HikSpace space(data, params.k, init);
    result = detail::lloyd(data, params, space, progress, world);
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
