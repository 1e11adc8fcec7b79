// Choosing between an exact kernel SVM and its linear-time counterpart by
// memory (`--classifier auto`): the exact SVMs (HikSvm, KernelSvm) train on
// the n x n Gram matrix of the training set (n^2 floats: 36 MB for 3000
// images, 14.4 GB for 60,000), the linear-time ones (HikLinearSvm for the
// intersection kernel, LinearSvm otherwise) on the samples' rows, in memory
// linear in n.
//
//   ClassifierChoice c = choose_classifier(HikSvmParams{}, n, 6200, core::available_memory_bytes());
//   AnyClassifier svm = AnyClassifier::train(c.params, X, labels, 15);
//   require_gram_fits(HikSvmParams{}, n, limit);   // throws the "use --classifier hik-linear" message
//
// Cost: O(1).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "classifiers/any_classifier.hpp"

namespace centrist::classifiers {

/// n x n x sizeof(float): the Gram matrix of n training samples (saturating).
std::uint64_t gram_matrix_bytes(std::size_t n);

/// Whether the classifier trains on the n x n Gram matrix (hik-svm, kernel-svm).
bool needs_gram_matrix(const ClassifierParams& params) noexcept;

/// The classifier with training linear in n that approximates `exact`:
/// hik-linear (its defaults, `exact`'s multi-class strategy and class
/// weights) for the intersection kernel (HikSvm, or KernelSvm with the HIK
/// kernel), the linear SVM for another kernel (the paper's, C = 2^-5 on
/// [-1, 1]-scaled features, with `exact`'s multi-class parameters: LIBSVM's
/// one-vs-one for PACT). A classifier without a Gram matrix is returned as it is.
ClassifierParams linear_time_counterpart(const ClassifierParams& exact);

struct ClassifierChoice {
  ClassifierParams params;
  bool exact = false;            ///< the exact kernel SVM was kept
  std::uint64_t gram_bytes = 0;  ///< its Gram matrix
  std::string reason;            ///< one line for the user
};

/// `exact` when its Gram matrix of n_train samples fits `memory_budget`
/// bytes (or it needs none), else linear_time_counterpart(exact). The
/// reason names the sizes; `dimension` (of the features) sizes the
/// counterpart's weights in it.
ClassifierChoice choose_classifier(const ClassifierParams& exact, std::size_t n_train, std::size_t dimension,
                                   std::uint64_t memory_budget);

/// Throws ResourceError when `params` is an exact kernel SVM whose Gram
/// matrix of n_train samples exceeds `memory_limit` bytes: "the Gram matrix
/// of N training samples needs X, more than the memory limit Y; use
/// --classifier hik-linear (or linear-svm) ... or --classifier auto".
void require_gram_fits(const ClassifierParams& params, std::size_t n_train, std::uint64_t memory_limit);

/// What training on n_train samples of `dimension` values uses: with
/// `automatic`, choose_classifier(params, ...).params; else `params` after
/// require_gram_fits. memory_limit 0 means core::available_memory_bytes().
/// @throws ResourceError as require_gram_fits (not with `automatic`).
ClassifierParams classifier_for_memory(const ClassifierParams& params, bool automatic, std::size_t n_train,
                                       std::size_t dimension, std::uint64_t memory_limit);

}  // namespace centrist::classifiers
