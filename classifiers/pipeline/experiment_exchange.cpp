#include "classifiers/pipeline/experiment_exchange.hpp"

#include <string>

#include "core/byte_packing.hpp"

namespace centrist::pipeline::detail {
namespace {

// The parts of a split result the report uses (cv.chosen stays default:
// the report takes the choice from cv.points[cv.best]).
void put_split(core::ByteWriter& w, const SplitResult& s) {
  w.put(s.seed);
  w.put(s.resolution.side);
  w.put(s.mean_per_class_accuracy);
  w.put(s.overall_accuracy);
  const auto& counts = s.confusion.counts();
  w.put<std::int32_t>(s.confusion.num_classes());
  w.raw(counts.data(), static_cast<std::size_t>(counts.size()) * sizeof(std::int64_t));
  w.put<std::uint64_t>(s.stage_seconds.size());
  for (const auto& [stage, seconds] : s.stage_seconds) {
    w.put_string(stage);
    w.put(seconds);
  }
  w.put<std::uint8_t>(s.cv.has_value());
  if (!s.cv) return;
  w.put(s.cv->folds);
  w.put_vector(s.cv->points);
  w.put<std::uint64_t>(s.cv->best);
}

SplitResult get_split(core::ByteReader& r) {
  SplitResult s;
  s.seed = r.get<std::uint64_t>();
  s.resolution.side = r.get<int>();
  s.mean_per_class_accuracy = r.get<double>();
  s.overall_accuracy = r.get<double>();
  const int classes = r.get<std::int32_t>();
  s.confusion = classifiers::ConfusionMatrix(classes);
  classifiers::ConfusionMatrix::Counts counts(classes, classes);
  r.raw(counts.data(), static_cast<std::size_t>(counts.size()) * sizeof(std::int64_t));
  for (int t = 0; t < classes; ++t)
    for (int p = 0; p < classes; ++p)
      for (std::int64_t n = 0; n < counts(t, p); ++n) s.confusion.add(t, p);
  const auto stages = r.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < stages; ++k) {
    std::string stage = r.get_string();
    s.stage_seconds[stage] = r.get<double>();
  }
  if (r.get<std::uint8_t>() == 0) return s;
  classifiers::CvResult cv;
  cv.folds = r.get<int>();
  cv.points = r.get_vector<classifiers::CvPoint>();
  cv.best = r.get<std::uint64_t>();
  s.cv = std::move(cv);
  return s;
}

}  // namespace

UnitOwners::UnitOwners(const std::vector<ExperimentConfig>& configs, const core::Collective& world)
    : rank_(world.rank()), size_(world.size()) {
  std::vector<std::string> keys;
  for (const auto& c : configs) {
    const std::string key = encoder_key(c.params);
    std::size_t k = 0;
    while (k < keys.size() && keys[k] != key) ++k;
    if (k == keys.size()) keys.push_back(key);
    key_of_.push_back(k);
  }
  keys_ = keys.size();
}

int UnitOwners::owner(int split, std::size_t config) const noexcept {
  const std::size_t unit = static_cast<std::size_t>(split) * keys_ + key_of_[config];
  return static_cast<int>(unit % static_cast<std::size_t>(size_));
}

void exchange_results(core::Collective& world, const UnitOwners& owners, ExperimentResult& result) {
  if (!world.distributed()) return;
  core::ByteWriter w;
  for (std::size_t ci = 0; ci < result.configs.size(); ++ci) {
    auto& splits = result.configs[ci].splits;
    for (std::size_t s = 0; s < splits.size(); ++s)
      if (owners.mine(static_cast<int>(s), ci)) put_split(w, splits[s]);
  }
  const core::GatheredBytes parts = world.all_gather(w.bytes());
  // Each rank's units, in the order it wrote them.
  for (int r = 0; r < world.size(); ++r) {
    if (r == world.rank()) continue;
    core::ByteReader in(parts.part(r));
    for (std::size_t ci = 0; ci < result.configs.size(); ++ci) {
      auto& splits = result.configs[ci].splits;
      for (std::size_t s = 0; s < splits.size(); ++s) {
        if (owners.owner(static_cast<int>(s), ci) != r) continue;
        splits[s] = get_split(in);
        for (const auto& [stage, sec] : splits[s].stage_seconds) result.stage_seconds[stage] += sec;
      }
    }
  }
}

}  // namespace centrist::pipeline::detail
