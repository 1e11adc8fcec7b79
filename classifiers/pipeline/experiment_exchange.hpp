// How the ranks of an MPI job share an experiment (internal to the
// pipeline library): the work units are (split, encoder) pairs, the
// configurations of one split that share features (experiment.cpp's
// encoder key), dealt round robin over the ranks; each rank runs its units
// whole and the results are exchanged at the end, so every rank holds the
// one-process result (timings aside).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "classifiers/pipeline/experiment.hpp"
#include "core/collective.hpp"

namespace centrist::pipeline::detail {

/// Settings that determine an encoder's features: configurations with the
/// same key share them within a split (experiment.cpp).
std::string encoder_key(const TrainParams& p);

/// Which rank runs configuration `config` of split `split`: unit
/// split * keys + (the index of its encoder key among the distinct keys in
/// configuration order), modulo the ranks.
class UnitOwners {
 public:
  UnitOwners(const std::vector<ExperimentConfig>& configs, const core::Collective& world);
  int owner(int split, std::size_t config) const noexcept;
  bool mine(int split, std::size_t config) const noexcept { return owner(split, config) == rank_; }

 private:
  std::vector<std::size_t> key_of_;  // configuration -> distinct key index
  std::size_t keys_ = 0;
  int rank_ = 0, size_ = 1;
};

/// Every rank's results of its own units into `result` on every rank (and
/// their stage times into result.stage_seconds). One process: nothing.
void exchange_results(core::Collective& world, const UnitOwners& owners, ExperimentResult& result);

}  // namespace centrist::pipeline::detail
