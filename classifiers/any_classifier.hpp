// One value that holds any trained classifier (or none), with a kind and a
// Boost.Serialization of its own, so that a model can keep "the classifier"
// in one archived field without Boost's polymorphic pointer export: the
// archive holds the kind name and then that type's fields.
//
//   AnyClassifier c = AnyClassifier::train(default_params(ClassifierKind::hik_svm), X, labels, 15);
//   int label = c.get().predict(x);
//   if (const HikSvm* svm = c.get_if<HikSvm>()) svm->solver_stats();
//   ar & make_nvp("classifier", c);                 // in the owner's serialize()
//
// Parameters travel as one variant too (ClassifierParams), so a command line
// can pick the kind and tweak the defaults of that kind.
// Saving an empty AnyClassifier, or one holding an untrained classifier,
// throws std::logic_error. BOOST_CLASS_VERSION 0 (a new kind adds a name, not
// a version: files of the older kinds load unchanged).
#pragma once

#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>

#include <boost/serialization/nvp.hpp>
#include <boost/serialization/split_member.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/version.hpp>

#include "classifiers/classifier.hpp"
#include "classifiers/hik_linear_svm.hpp"
#include "classifiers/hik_svm.hpp"
#include "classifiers/kernel_svm.hpp"
#include "classifiers/linear_svm.hpp"
#include "classifiers/nearest_neighbor.hpp"

namespace centrist::classifiers {

/// Parameters of one classifier kind.
using ClassifierParams =
    std::variant<HikSvmParams, KernelSvmParams, LinearSvmParams, NearestNeighborParams, HikLinearSvmParams>;

/// The kind a parameter set trains.
ClassifierKind kind_of(const ClassifierParams& params) noexcept;
/// The paper defaults of a kind (see each Params struct).
ClassifierParams default_params(ClassifierKind kind);
/// Calls validate() of the held parameters.
void validate(const ClassifierParams& params);

class AnyClassifier {
 public:
  AnyClassifier() = default;
  /// An untrained classifier of the kind of `params`.
  explicit AnyClassifier(const ClassifierParams& params);
  template <class T>
    requires(std::is_same_v<T, HikSvm> || std::is_same_v<T, KernelSvm> || std::is_same_v<T, LinearSvm> ||
             std::is_same_v<T, NearestNeighbor> || std::is_same_v<T, HikLinearSvm>)
  AnyClassifier(T classifier) : value_(std::move(classifier)) {}  // NOLINT(google-explicit-constructor)

  /// Builds the classifier of `params` and trains it (Classifier::train).
  static AnyClassifier train(const ClassifierParams& params, const RowsRef& X, const std::vector<int>& labels,
                             int num_classes, Progress& progress = no_progress());

  bool empty() const noexcept { return std::holds_alternative<std::monostate>(value_); }
  bool trained() const noexcept { return !empty() && get().trained(); }
  /// @throws std::logic_error when empty.
  ClassifierKind kind() const;
  /// @throws std::logic_error when empty.
  Classifier& get();
  const Classifier& get() const;
  template <class T>
  const T* get_if() const noexcept {
    return std::get_if<T>(&value_);
  }
  template <class T>
  T* get_if() noexcept {
    return std::get_if<T>(&value_);
  }

  template <class Archive>
  void save(Archive& ar, const unsigned int /*version*/) const {
    if (!trained()) throw std::logic_error("saving AnyClassifier: no trained classifier");
    std::string name = to_string(kind());
    ar& boost::serialization::make_nvp("kind", name);
    std::visit(
        [&ar](const auto& c) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(c)>, std::monostate>) {
            ar& boost::serialization::make_nvp("classifier", c);
          }
        },
        value_);
  }
  template <class Archive>
  void load(Archive& ar, const unsigned int /*version*/) {
    std::string name;
    ar& boost::serialization::make_nvp("kind", name);
    switch (classifier_kind_from_string(name)) {
      case ClassifierKind::hik_svm: value_ = HikSvm(); break;
      case ClassifierKind::kernel_svm: value_ = KernelSvm(); break;
      case ClassifierKind::linear_svm: value_ = LinearSvm(); break;
      case ClassifierKind::nearest_neighbor: value_ = NearestNeighbor(); break;
      case ClassifierKind::hik_linear: value_ = HikLinearSvm(); break;
    }
    std::visit(
        [&ar](auto& c) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(c)>, std::monostate>) {
            ar& boost::serialization::make_nvp("classifier", c);
          }
        },
        value_);
  }
  BOOST_SERIALIZATION_SPLIT_MEMBER()

 private:
  std::variant<std::monostate, HikSvm, KernelSvm, LinearSvm, NearestNeighbor, HikLinearSvm> value_;
};

}  // namespace centrist::classifiers

BOOST_CLASS_VERSION(centrist::classifiers::AnyClassifier, 0)
