#include "codebook/kmeans_lloyd.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "codebook/parallel_blocks.hpp"
#include "core/clock.hpp"
#include "kernels/argmin.hpp"

namespace centrist::codebook::detail {
namespace {

using kernels::first_equal;
using kernels::min_value;

constexpr std::size_t kGrain = 512;  // points per parallel task (and per chunk of the assignment step)
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string format_iteration(const KMeansIteration& it) {
  char line[160];
  std::snprintf(line, sizeof line, "iteration %3d: objective %.6g, %zu changed, %.1f%% of distances, %.3f s",
                it.iteration, it.objective, it.changed, 100.0 * it.distance_fraction, it.seconds);
  return line;
}

// Bounds kept per point (the groups are the blocks of 16 centres): an upper
// bound on the distance to the assigned centre and, for each group, a lower
// bound on the distance to its centres (other than the assigned one). All
// bounds are in distance units (square roots), rounded outwards, with a
// margin eps2 on squared distances for the HIK rounding error: a point or
// group is skipped only when the exact computation would certainly give the
// same label.
inline double round_up(double x) { return x * (1.0 + 0x1.0p-50); }
inline float round_down_float(double x) { return static_cast<float>(x * (1.0 - 0x1.0p-22)); }

// Where a point of the chunk stands in the assignment step.
enum class Mode : std::uint8_t {
  done,     // label decided (kept by a filter, or every group computed)
  partial,  // the groups whose bound does not exceed best_u still to compute
};

struct PointState {
  Mode mode = Mode::done;
  bool filtered = false;  // went through the bounds (not fresh): the old centre's bound is updated
  int best = -1;
  double best_d2 = kInf, d2a = kInf, best_u = kInf;
};

// The state of the iterations (labels, bounds, centre movements) and one step each.
template <class Space>
class Lloyd {
 public:
  Lloyd(const PatchSet& data, const KMeansParams& params, Space& space, core::Collective& world)
      : data_(data), params_(params), space_(space), layout_(space.layout()), n_(data.size()),
        groups_(static_cast<std::size_t>(layout_.groups)), bounds_(params.accelerated), world_(world),
        mine_(core::shard_of(n_, world)) {
    next_.assign(n_, -1);
    upper_.assign(bounds_ ? n_ : 0, kInf);
    lower_.assign(bounds_ ? n_ * groups_ : 0, 0.0f);
    fresh_.assign(n_, 1);  // bounds unknown: compute everything
    movement_.assign(static_cast<std::size_t>(params.k), 0.0);
    group_move_.assign(groups_, 0.0);
  }

  KMeansResult run(Progress& progress);

 private:
  // Scratch of one chunk of points.
  struct Chunk {
    std::size_t begin = 0, size = 0;
    std::vector<PointState> state;
    std::vector<double> gmin;                  // size x groups: smallest distance per computed group
    std::vector<std::uint8_t> computed;        // size x groups
    std::vector<double> best_group;            // size x kLanes: the distances of the best centre's group
    std::vector<double> dist;                  // all slots of one point (spaces computing all at once)
    std::vector<std::size_t> points, rows;     // of one group's batch: point indices, chunk rows
    std::vector<double> group_dist;            // points x kLanes
    std::uint64_t evals = 0;
  };

  std::uint64_t assign_step();
  std::uint64_t share(std::vector<int>& labels, std::uint64_t extra);
  void combine(std::uint64_t& evaluations, std::size_t& changed);
  void assign_chunk(Chunk& c, typename Space::Scratch& scratch);
  void filter_point(Chunk& c, std::size_t r, typename Space::Scratch& scratch);
  void compute_groups(Chunk& c);
  void consider(Chunk& c, std::size_t r, int g, const double* d) const;
  void finish_point(Chunk& c, std::size_t r);
  std::size_t apply_moves(std::size_t begin, std::size_t end);
  std::size_t repair_empty_clusters();
  void update_centres();

  const PatchSet& data_;
  const KMeansParams& params_;
  Space& space_;
  const SlotLayout& layout_;
  const std::size_t n_, groups_;
  const bool bounds_;
  core::Collective& world_;
  const core::Shard mine_;  // the points this rank assigns
  std::vector<int> label_, next_;
  std::vector<double> upper_;
  std::vector<float> lower_;
  std::vector<std::uint8_t> fresh_;
  std::vector<double> movement_, group_move_;
};

// Group g's distances d (kLanes) for point r of the chunk. Slots of a group
// hold ascending centre indices: the first equal is the lowest.
template <class Space>
void Lloyd<Space>::consider(Chunk& c, std::size_t r, int g, const double* d) const {
  PointState& s = c.state[r];
  const double m = min_value(d, kLanes);
  c.gmin[r * groups_ + static_cast<std::size_t>(g)] = m;
  if (m <= s.best_d2) {
    const int j = layout_.centre_of_slot[static_cast<std::size_t>(g * kLanes + first_equal(d, kLanes, m))];
    if (m < s.best_d2 || j < s.best) {
      s.best_d2 = m;
      s.best = j;
    }
  }
  if (s.best >= 0 && layout_.group_of(s.best) == g) std::copy_n(d, kLanes, c.best_group.data() + r * kLanes);
}

// The filters of one point (a point the bounds leave alone is done here).
template <class Space>
void Lloyd<Space>::filter_point(Chunk& c, std::size_t r, typename Space::Scratch& scratch) {
  const std::size_t i = c.begin + r;
  PointState& s = c.state[r];
  s = PointState{};
  std::fill_n(c.computed.data() + r * groups_, groups_, std::uint8_t{0});
  if (bounds_ && !fresh_[i]) {
    s.filtered = true;
    const int a = label_[i];
    float* lb = lower_.data() + i * groups_;
    // Global filter.
    double u = round_up(upper_[i] + movement_[static_cast<std::size_t>(a)]);
    double glb = kInf;
    for (std::size_t g = 0; g < groups_; ++g) {
      lb[g] = round_down_float(static_cast<double>(lb[g]) - group_move_[g]);
      glb = std::min(glb, static_cast<double>(lb[g]));
    }
    if (u >= glb) {
      s.d2a = space_.one(i, a);
      ++c.evals;
      u = round_up(std::sqrt(s.d2a + space_.eps2()));
    }
    if (u < glb) {
      upper_[i] = u;
      next_[i] = a;
      s.mode = Mode::done;
      s.filtered = false;
      s.best = -2;  // finished: no bound update
      return;
    }
    upper_[i] = u;
    // Group filter: groups whose bound exceeds the best distance so far are
    // skipped. When most groups must be looked at, one pass over all centres
    // is cheaper.
    int open = 0;
    for (std::size_t g = 0; g < groups_; ++g) open += static_cast<double>(lb[g]) <= u;
    if (2 * open <= layout_.groups) {
      s.mode = Mode::partial;
      s.best = a;
      s.best_d2 = s.d2a;
      s.best_u = u;
      return;
    }
  }
  // Every slot in one pass (cheaper than group by group: each non-zero's
  // table row or broadcast serves all slots).
  space_.all(i, scratch, c.dist.data());
  c.evals += static_cast<std::uint64_t>(params_.k);
  std::fill_n(c.computed.data() + r * groups_, groups_, std::uint8_t{1});
  for (int g = 0; g < layout_.groups; ++g) consider(c, r, g, c.dist.data() + g * kLanes);
  s.mode = Mode::done;
}

// The groups in ascending order over the chunk's partial points.
template <class Space>
void Lloyd<Space>::compute_groups(Chunk& c) {
  for (int g = 0; g < layout_.groups; ++g) {
    const auto gi = static_cast<std::size_t>(g);
    c.points.clear();
    std::vector<std::size_t>& rows = c.rows;
    rows.clear();
    for (std::size_t r = 0; r < c.size; ++r) {
      const PointState& s = c.state[r];
      if (s.mode != Mode::partial || static_cast<double>(lower_[(c.begin + r) * groups_ + gi]) > s.best_u) continue;
      c.points.push_back(c.begin + r);
      rows.push_back(r);
    }
    if (c.points.empty()) continue;
    c.group_dist.resize(c.points.size() * kLanes);
    space_.groups(c.points.data(), c.points.size(), g, c.group_dist.data());
    for (std::size_t p = 0; p < rows.size(); ++p) {
      const std::size_t r = rows[p];
      PointState& s = c.state[r];
      c.evals += kLanes;
      c.computed[r * groups_ + gi] = 1;
      const double before = s.best_d2;
      consider(c, r, g, c.group_dist.data() + p * kLanes);
      if (s.best_d2 < before) s.best_u = round_up(std::sqrt(s.best_d2 + space_.eps2()));
    }
  }
}

// The label and the bounds of one point once its groups are computed.
template <class Space>
void Lloyd<Space>::finish_point(Chunk& c, std::size_t r) {
  const std::size_t i = c.begin + r;
  PointState& s = c.state[r];
  if (s.best == -2) return;  // kept by the filters
  const std::uint8_t* computed = c.computed.data() + r * groups_;
  float* lb = bounds_ ? lower_.data() + i * groups_ : nullptr;
  const double eps2 = space_.eps2();
  const int a = label_[i];
  // The old centre now counts in its group's bound.
  if (s.filtered && s.best != a) {
    const auto ga = static_cast<std::size_t>(layout_.group_of(a));
    if (!computed[ga]) lb[ga] = std::min(lb[ga], round_down_float(std::sqrt(std::max(0.0, s.d2a - eps2))));
  }
  next_[i] = s.best;
  if (!bounds_) return;
  fresh_[i] = 0;
  upper_[i] = round_up(std::sqrt(s.best_d2 + eps2));
  const auto best_group = static_cast<std::size_t>(layout_.group_of(s.best));
  for (std::size_t g = 0; g < groups_; ++g) {
    if (!computed[g]) continue;
    double m = c.gmin[r * groups_ + g];
    if (g == best_group) {
      // The best centre's group: the smallest distance of the others.
      const double* d = c.best_group.data() + r * kLanes;
      const int slot = layout_.slot_of[static_cast<std::size_t>(s.best)] - static_cast<int>(g) * kLanes;
      const double left = slot > 0 ? min_value(d, slot) : kInf;
      const double right = slot + 1 < kLanes ? min_value(d + slot + 1, kLanes - slot - 1) : kInf;
      m = std::min(left, right);
    }
    lb[g] = m == kInf ? std::numeric_limits<float>::infinity() : round_down_float(std::sqrt(std::max(0.0, m - eps2)));
  }
}

template <class Space>
void Lloyd<Space>::assign_chunk(Chunk& c, typename Space::Scratch& scratch) {
  c.state.resize(c.size);
  c.gmin.resize(c.size * groups_);
  c.computed.resize(c.size * groups_);
  c.best_group.resize(c.size * kLanes);
  for (std::size_t r = 0; r < c.size; ++r) filter_point(c, r, scratch);
  compute_groups(c);
  for (std::size_t r = 0; r < c.size; ++r) finish_point(c, r);
}

// Assignment step: every point independently (thread-count independent).
// Each point's label depends on its own bounds and the centres only, so the
// ranks' blocks give the labels of one process.
template <class Space>
std::uint64_t Lloyd<Space>::assign_step() {
  std::atomic<std::uint64_t> evaluations{0};
  parallel_blocks(mine_.size(), kGrain, [&](std::size_t first, std::size_t last) {
    const std::size_t begin = mine_.begin + first, end = mine_.begin + last;
    auto scratch = space_.scratch();
    Chunk c;
    c.dist.resize(static_cast<std::size_t>(layout_.kpad));
    for (c.begin = begin; c.begin < end; c.begin += kGrain) {
      c.size = std::min(kGrain, end - c.begin);
      assign_chunk(c, scratch);
    }
    evaluations += c.evals;
  });
  // Partial sums: the counts go with the sums (combine); else the new labels.
  if constexpr (Space::kPartialSums) return evaluations.load();
  else return share(next_, evaluations.load());
}

// Every rank's block of `labels` on every rank (label + 1 in its block, 0
// elsewhere, summed), and the sum of `extra` over the ranks.
template <class Space>
std::uint64_t Lloyd<Space>::share(std::vector<int>& labels, std::uint64_t extra) {
  if (!world_.distributed()) return extra;
  std::vector<std::int64_t> all(n_ + 1, 0);
  for (std::size_t i = mine_.begin; i < mine_.end; ++i) all[i] = labels[i] + 1;
  all[n_] = static_cast<std::int64_t>(extra);
  world_.sum(all);
  for (std::size_t i = 0; i < n_; ++i) labels[i] = static_cast<int>(all[i] - 1);
  return static_cast<std::uint64_t>(all[n_]);
}

// Partial sums: every rank's member sums, distance evaluations and changes added up.
template <class Space>
void Lloyd<Space>::combine(std::uint64_t& evaluations, std::size_t& changed) {
  if constexpr (Space::kPartialSums) {
    std::int64_t counts[2] = {static_cast<std::int64_t>(evaluations), static_cast<std::int64_t>(changed)};
    space_.combine(world_, counts);
    evaluations = static_cast<std::uint64_t>(counts[0]);
    changed = static_cast<std::size_t>(counts[1]);
  }
}

// Applies the changes of points [begin, end) (integer statistics: the order
// does not matter).
template <class Space>
std::size_t Lloyd<Space>::apply_moves(std::size_t begin, std::size_t end) {
  std::size_t changed = 0;
  for (std::size_t i = begin; i < end; ++i) {
    if (next_[i] == label_[i]) continue;
    space_.move({i, label_[i], next_[i]});
    label_[i] = next_[i];
    ++changed;
  }
  return changed;
}

// Empty clusters take the points farthest from their (current) centres.
template <class Space>
std::size_t Lloyd<Space>::repair_empty_clusters() {
  bool any_empty = false;
  for (int j = 0; j < params_.k; ++j) any_empty |= space_.size(j) == 0;
  if (!any_empty) return 0;
  // Partial sums: the other ranks' labels are needed here (rarely).
  if constexpr (Space::kPartialSums) share(label_, 0);
  std::vector<double> far(n_);
  parallel_blocks(n_, kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) far[i] = space_.one(i, label_[i]);
  });
  std::size_t changed = 0;
  for (int j = 0; j < params_.k; ++j) {
    if (space_.size(j) != 0) continue;
    std::size_t pick = n_;
    double pick_d = -1.0;
    for (std::size_t i = 0; i < n_; ++i) {
      if (far[i] > pick_d && space_.size(label_[i]) > 1) {
        pick_d = far[i];
        pick = i;
      }
    }
    if (pick == n_) throw std::invalid_argument("kmeans: fewer distinct patches than clusters");
    if constexpr (Space::kPartialSums) space_.move_everywhere({pick, label_[pick], j}, mine_.begin <= pick && pick < mine_.end);
    else space_.move({pick, label_[pick], j});
    label_[pick] = j;
    far[pick] = -1.0;
    fresh_[pick] = 1;
    ++changed;
  }
  return changed;
}

template <class Space>
void Lloyd<Space>::update_centres() {
  space_.update(movement_);
  for (std::size_t g = 0; g < groups_; ++g) {
    double m = 0;
    for (int t = 0; t < kLanes; ++t) {
      const int j = layout_.centre_of_slot[g * kLanes + static_cast<std::size_t>(t)];
      if (j >= 0) m = std::max(m, movement_[static_cast<std::size_t>(j)]);
    }
    group_move_[g] = m;
  }
}

template <class Space>
KMeansResult Lloyd<Space>::run(Progress& progress) {
  KMeansResult result;
  label_.assign(n_, -1);
  ProgressTask task(progress, params_.kernel == CodebookKernel::hik ? "k-means (hik)" : "k-means (euclidean)",
                    static_cast<std::size_t>(params_.max_iterations));
  for (int iteration = 1; iteration <= params_.max_iterations; ++iteration) {
    const auto start = std::chrono::steady_clock::now();
    std::uint64_t evaluations = assign_step();
    // Partial sums: each rank moves its own points; else every rank all of them.
    std::size_t changed = Space::kPartialSums ? apply_moves(mine_.begin, mine_.end) : apply_moves(0, n_);
    combine(evaluations, changed);
    changed += repair_empty_clusters();
    update_centres();
    KMeansIteration it;
    it.iteration = iteration;
    it.objective = space_.objective();
    it.changed = changed;
    it.distance_fraction = static_cast<double>(evaluations) / (static_cast<double>(n_) * params_.k);
    it.seconds = core::seconds_since(start);
    const double previous = result.history.empty() ? kInf : result.history.back().objective;
    result.history.push_back(it);
    task.note(format_iteration(it));
    task.advance();
    if (iteration > 1 && (changed == 0 || previous - it.objective <= params_.tolerance * previous)) {
      result.converged = true;
      break;
    }
  }
  char summary[128];
  std::snprintf(summary, sizeof summary, "%d iterations, objective %.6g%s", result.iterations(), result.objective(),
                result.converged ? "" : " (iteration cap reached)");
  task.set_summary(summary);
  if constexpr (Space::kPartialSums) share(label_, 0);  // each rank knows its own points' labels only
  result.labels = std::move(label_);
  return result;
}

}  // namespace

KMeansResult lloyd(const PatchSet& data, const KMeansParams& params, EuclideanSpace& space, Progress& progress,
                   core::Collective& world) {
  return Lloyd<EuclideanSpace>(data, params, space, world).run(progress);
}

KMeansResult lloyd(const PatchSet& data, const KMeansParams& params, HikSpace& space, Progress& progress,
                   core::Collective& world) {
  return Lloyd<HikSpace>(data, params, space, world).run(progress);
}

}  // namespace centrist::codebook::detail
