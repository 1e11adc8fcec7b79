#include "support/synthetic_data.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/random.hpp"

namespace centrist::testing {
namespace {

constexpr int kRegions = 4;  // image quadrants with their own word preferences

// Cumulative distribution, sampled by binary search.
struct Categorical {
  std::vector<double> cdf;
  int sample(core::Rng& rng) const {
    const double u = rng.uniform() * cdf.back();
    return static_cast<int>(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin());
  }
};

// Blocks of levels 0..2 containing the point (x, y) in [0, 1)^2, in core's
// order (spatial_pyramid.hpp: level by level, regular blocks row-major then
// shifted blocks row-major). Half-block boundaries at k / 2^(l+1).
void blocks_containing(double x, double y, std::vector<int>& out) {
  out.clear();
  int base = 0;
  for (int level = 0; level <= 2; ++level) {
    const int g = 1 << level;
    const int hx = static_cast<int>(x * 2 * g);  // half-block index 0..2g-1
    const int hy = static_cast<int>(y * 2 * g);
    out.push_back(base + (hy / 2) * g + hx / 2);
    base += g * g;
    const int s = g - 1;  // shifted grid: block i spans half-blocks 2i+1, 2i+2
    if (s > 0) {
      const int sx = (hx - 1) / 2;
      const int sy = (hy - 1) / 2;
      if (hx >= 1 && hy >= 1 && sx < s && sy < s) out.push_back(base + sy * s + sx);
      base += s * s;
    }
  }
}

}  // namespace

void SyntheticBowParams::validate() const {
  if (num_classes < 2 || per_class < 1 || words < 2 || grid < 1 || topic_words < 1 || topic_words > words ||
      !(topic_weight >= 0 && topic_weight <= 1) || !(max_confusion >= 0 && max_confusion <= 1)) {
    throw std::invalid_argument("SyntheticBowParams: a value is out of range");
  }
}

SyntheticData synthetic_bow(const SyntheticBowParams& p) {
  p.validate();
  const int K = p.words;
  constexpr int kBlocks = 31;
  // Shared Zipf background over a random permutation of the words.
  core::Rng setup(core::derive_seed(p.seed, 0));
  std::vector<int> order(static_cast<std::size_t>(K));
  std::iota(order.begin(), order.end(), 0);
  setup.shuffle(order);
  std::vector<double> background(static_cast<std::size_t>(K));
  for (int r = 0; r < K; ++r) background[static_cast<std::size_t>(order[static_cast<std::size_t>(r)])] = 1.0 / (r + 1.0);
  const double bg_sum = std::accumulate(background.begin(), background.end(), 0.0);
  // Per class and region: background plus favourite words with Zipf weights.
  std::vector<Categorical> dist(static_cast<std::size_t>(p.num_classes * kRegions));
  for (int c = 0; c < p.num_classes; ++c) {
    for (int g = 0; g < kRegions; ++g) {
      std::vector<double> w(static_cast<std::size_t>(K));
      for (int k = 0; k < K; ++k) w[static_cast<std::size_t>(k)] = (1.0 - p.topic_weight) * background[static_cast<std::size_t>(k)] / bg_sum;
      std::vector<double> topic(static_cast<std::size_t>(p.topic_words));
      double tsum = 0;
      for (int t = 0; t < p.topic_words; ++t) tsum += (topic[static_cast<std::size_t>(t)] = 1.0 / (t + 1.0));
      for (int t = 0; t < p.topic_words; ++t) {
        w[setup.below(static_cast<std::uint64_t>(K))] += p.topic_weight * topic[static_cast<std::size_t>(t)] / tsum;
      }
      Categorical& cat = dist[static_cast<std::size_t>(c * kRegions + g)];
      cat.cdf.resize(w.size());
      std::partial_sum(w.begin(), w.end(), cat.cdf.begin());
    }
  }
  const int n = p.num_classes * p.per_class;
  SyntheticData d;
  d.X = kernels::RowMatrixXf::Zero(n, K * kBlocks);
  d.labels.resize(static_cast<std::size_t>(n));
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 8), [&](const tbb::blocked_range<int>& r) {
    std::vector<int> blocks;
    for (int i = r.begin(); i < r.end(); ++i) {
      const int c = i / p.per_class;
      d.labels[static_cast<std::size_t>(i)] = c;
      core::Rng rng(core::derive_seed(p.seed, static_cast<std::uint64_t>(i) + 1));
      int other = static_cast<int>(rng.below(static_cast<std::uint64_t>(p.num_classes - 1)));
      if (other >= c) ++other;
      const double confusion = rng.uniform() * p.max_confusion;
      float* row = d.X.row(i).data();
      for (int gy = 0; gy < p.grid; ++gy) {
        for (int gx = 0; gx < p.grid; ++gx) {
          const double x = (gx + 0.5) / p.grid;
          const double y = (gy + 0.5) / p.grid;
          const int region = (y >= 0.5 ? 2 : 0) + (x >= 0.5 ? 1 : 0);
          const int source = rng.uniform() < confusion ? other : c;
          const int word = dist[static_cast<std::size_t>(source * kRegions + region)].sample(rng);
          blocks_containing(x, y, blocks);
          for (int b : blocks) row[b * K + word] += 1.0f;
        }
      }
    }
  });
  return d;
}

SyntheticData synthetic_blobs(int num_classes, int per_class, int dimension, double separation, std::uint64_t seed) {
  if (num_classes < 2 || per_class < 1 || dimension < 1) throw std::invalid_argument("synthetic_blobs: sizes must be positive");
  core::Rng setup(core::derive_seed(seed, 0));
  kernels::RowMatrixXd centres(num_classes, dimension);
  for (int c = 0; c < num_classes; ++c)
    for (int j = 0; j < dimension; ++j) centres(c, j) = (setup.uniform() * 2.0 - 1.0) * separation;
  const int n = num_classes * per_class;
  SyntheticData d;
  d.X.resize(n, dimension);
  d.labels.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int c = i / per_class;
    d.labels[static_cast<std::size_t>(i)] = c;
    core::Rng rng(core::derive_seed(seed, static_cast<std::uint64_t>(i) + 1));
    for (int j = 0; j < dimension; ++j) {
      // Box-Muller (portable, unlike std::normal_distribution).
      const double u1 = 1.0 - rng.uniform();
      const double u2 = rng.uniform();
      const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
      d.X(i, j) = static_cast<float>(centres(c, j) + z);
    }
  }
  return d;
}

void split_per_class(const SyntheticData& all, int num_classes, int train_per_class, SyntheticData& train,
                     SyntheticData& test) {
  std::vector<int> seen(static_cast<std::size_t>(num_classes), 0);
  std::vector<Eigen::Index> tr, te;
  for (std::size_t i = 0; i < all.labels.size(); ++i) {
    const int c = all.labels[i];
    if (c < 0 || c >= num_classes) throw std::invalid_argument("split_per_class: label out of range");
    (seen[static_cast<std::size_t>(c)]++ < train_per_class ? tr : te).push_back(static_cast<Eigen::Index>(i));
  }
  const auto take = [&](const std::vector<Eigen::Index>& rows, SyntheticData& out) {
    out.X.resize(static_cast<Eigen::Index>(rows.size()), all.X.cols());
    out.labels.resize(rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) {
      out.X.row(static_cast<Eigen::Index>(k)) = all.X.row(rows[k]);
      out.labels[k] = all.labels[static_cast<std::size_t>(rows[k])];
    }
  };
  take(tr, train);
  take(te, test);
}

}  // namespace centrist::testing
