// Support vector machine with the histogram intersection kernel
// k(x, y) = sum_i min(x_i, y_i), the classifier of the bag-of-words
// pipeline (Wu & Rehg section IV, SPEC 4), with prediction whose cost does
// not grow with the number of support vectors (Maji, Berg & Malik, CVPR
// 2008; kernels/fast_hik.hpp).
//
//   HikSvm svm = train_hik_svm(X, labels, 15);              // HikSvmParams{} defaults
//   int c = svm.predict(x);
//   core::save_object("svm.cnt", "hik-svm", svm);
//
// Training: the Gram matrix of the training set (sparse-aware:
// kernels/sparse_kernels.hpp; n^2 * 4 bytes, 9 MB for n = 1500), computed
// once and shared by the binary problems (one-vs-rest by default, solved in
// parallel: multiclass.hpp) of the SMO solver (smo_solver.hpp). When the
// matrix would exceed cache_mb, rows are computed on demand and cached.
// Prediction (HikEvaluation):
//  - direct (the default): the kernel values of the query against every
//    support vector from their inverted index (hik_postings.hpp), then
//    sum_j coef_jt k_j per binary problem t. Cost O(postings of the query's
//    non-zero dimensions + n_sv T); blocks of queries share each posting.
//    Memory: the index, 8 bytes per support-vector non-zero (about 24 MB
//    for a 15-scene model), built in O(nnz) on the first prediction: a
//    deployed model predicts its first image without building anything large.
//  - exact: Maji-Berg tables over the support vectors (HikSumEvaluator: one
//    binary search per non-zero dimension of the query, shared by all
//    problems), O(z (log u + T)) per query for z non-zeros and u distinct
//    values per dimension, but (U + d) T * 16 bytes for U distinct
//    (dimension, value) pairs: hundreds of MB for pyramids with real
//    values. Built on first use. The evaluation of model files of version 0.
//  - table (HikSumTable, from the exact tables): O(z T) with the error bound
//    documented in kernels/hik_table.hpp (exact on small integer counts).
// All three give the naive sum over support vectors (naive_decisions()) up
// to float/double rounding; each gives the same bits for a query alone or
// among others, and after a save/load round trip. Queries with negative
// values (never bag-of-words vectors) take the naive path in direct mode.
// Saving archives parameters, support vectors and coefficients.
#pragma once

#include <cstddef>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <boost/serialization/nvp.hpp>
#include <boost/serialization/split_member.hpp>
#include <boost/serialization/vector.hpp>
#include <boost/serialization/version.hpp>

#include "classifiers/archive.hpp"
#include "classifiers/concrete_classifier.hpp"
#include "classifiers/task_classifier.hpp"
#include "classifiers/hik_postings.hpp"
#include "classifiers/multiclass.hpp"
#include "classifiers/smo_solver.hpp"
#include "kernels/fast_hik.hpp"
#include "kernels/hik_table.hpp"
#include "kernels/sparse_rows.hpp"

namespace centrist::classifiers {

enum class HikEvaluation {
  exact,   ///< Maji-Berg: sorted values + prefix sums, binary search
  table,   ///< piecewise-linear lookup table
  direct,  ///< kernel values from the support vectors' inverted index
};
/// "exact", "table", "direct".
std::string to_string(HikEvaluation evaluation);
/// @throws std::invalid_argument for another name.
HikEvaluation hik_evaluation_from_string(std::string_view name);

struct HikSvmParams {
  /// Our choice; the paper does not give one for HIK. On the plateau of the
  /// cross-validated accuracy of 15-scene BoW pyramids (per-level L1, the
  /// encoder's default), where LIBSVM's C = 1 is still on the rise
  /// (docs/experiments.md, "The SVM's C"). HIK values grow with the
  /// histogram mass, so re-tune C (or use --C auto) for unnormalised counts.
  double C = 8.0;
  SmoParams solver;             ///< LIBSVM defaults (tolerance 1e-3, shrinking)
  MulticlassParams multiclass;  ///< one-vs-rest, no class weights
  /// Our choice: direct, whose memory stays that of the support vectors
  /// (the exact tables of a 15-scene model took 650 MB and 2 s to build
  /// at every load).
  HikEvaluation evaluation = HikEvaluation::direct;
  int table_knots = 32;         ///< our choice (table mode): 32 knots per dimension
  /// Largest Gram matrix kept in memory, in MiB (our choice); above it, rows
  /// are computed on demand with this much cache per running problem.
  double cache_mb = 1024.0;

  /// @throws std::invalid_argument for C or cache_mb not finite and > 0,
  ///         table_knots < 2, or invalid solver / multiclass parameters.
  void validate() const;
  bool operator==(const HikSvmParams&) const = default;
};

class HikSvm final : public ConcreteClassifier<TaskClassifier, HikSvm, HikSvmParams, ClassifierKind::hik_svm> {
 public:
  explicit HikSvm(HikSvmParams params = {}) : ConcreteClassifier(std::move(params)) {}

  /// Switches between exact and table prediction (builds the table if needed).
  void set_evaluation(HikEvaluation evaluation, int table_knots = 32);

  /// The same by the naive sum over support vectors, O(n_sv d): the
  /// reference the fast evaluation is tested against.
  void naive_decisions(const float* x, double* out) const;

  const kernels::SparseRows& support_vectors() const noexcept { return support_; }
  /// support_vectors().rows() x tasks().size(): y_i alpha_i per task.
  const RowMatrixXd& coefficients() const noexcept { return coef_; }
  const Eigen::VectorXd& bias() const noexcept { return bias_; }
  const std::vector<SmoStats>& solver_stats() const noexcept { return stats_; }
  /// The Maji-Berg tables (built on first use).
  const kernels::HikSumEvaluator& evaluator() const;
  /// Bytes of the prediction structures built so far.
  std::size_t prediction_memory_bytes() const noexcept;

 private:
  void do_train(const RowsRef& X, const std::vector<int>& labels, int num_classes, Progress& progress) override;
  void do_scores_block(const RowsRef& X, Eigen::Index begin, Eigen::Index end, float* out) const override;
  /// With the configured evaluation.
  void compute_decisions(const float* x, double* out) const override;
  /// out[t] = sum_j coef_jt k[j] (+ bias), j ascending.
  void decisions_from_kernel(const float* k, double* out) const noexcept;
  /// Checks the loaded shape; drops the prediction structures of the previous state.
  void rebuild();
  /// The inverted index, the exact tables (and the table of table mode),
  /// each built once on first use, so that loading a model builds nothing.
  struct Tables;
  const HikPostings& postings() const;
  const Tables& tables() const;
  /// Whether the next `queries` kernel rows come from the support vectors'
  /// rows (hik_kernel_row) rather than the index: only for a model's first
  /// query, so that a one-image prediction builds no index (15-scene model:
  /// a query by rows 10 ms, building the index 15 ms and 10 MB, a query by
  /// the index 1.4 ms). The same bits either way.
  bool kernel_rows_from_support(std::size_t queries) const;
  static constexpr std::size_t kRowQueries = 1;

  friend ConcreteClassifier;
  static constexpr const char* kName = "HikSvm";
  template <class Archive>
  static void archive_fields(Archive& ar, HikSvm& s, unsigned int version);

  kernels::SparseRows support_;
  RowMatrixXd coef_;
  Eigen::VectorXd bias_;
  std::vector<SmoStats> stats_;
  // Shared by copies (the support vectors they derive from do not change);
  // train() and load() replace it.
  std::shared_ptr<Tables> tables_;
};

/// Trains a HikSvm (the convenience form of HikSvm(params).train(...)).
HikSvm train_hik_svm(const RowsRef& X, const std::vector<int>& labels, int num_classes,
                     const HikSvmParams& params = {}, Progress& progress = no_progress());

}  // namespace centrist::classifiers

namespace boost::serialization {
template <class Archive>
void serialize(Archive& ar, centrist::classifiers::HikSvmParams& p, const unsigned int /*version*/) {
  CENTRIST_ARCHIVE_FIELDS(ar, p, (C)(solver)(multiclass));
  centrist::classifiers::detail::archive_enum(ar, "evaluation", p.evaluation, centrist::classifiers::hik_evaluation_from_string);
  CENTRIST_ARCHIVE_FIELDS(ar, p, (table_knots)(cache_mb));
}
}  // namespace boost::serialization

template <class Archive>
void centrist::classifiers::HikSvm::archive_fields(Archive& ar, HikSvm& s, unsigned int /*version*/) {
  core::archive_named(ar, "tasks", s.tasks_, "support_vectors", s.support_, "coefficients", s.coef_, "bias", s.bias_,
                      "solver_stats", s.stats_);
}

BOOST_CLASS_VERSION(centrist::classifiers::HikSvmParams, 0)
BOOST_CLASS_VERSION(centrist::classifiers::HikSvm, 0)
