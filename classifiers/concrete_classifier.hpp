// What every concrete classifier has in the same form: its kind, its
// parameters (checked when it is made) and the serialize() that Boost calls.
// Written once here, so that a classifier's header declares only what is its
// own, and every model archive begins the same way: the parameters, the
// shape, then the classifier's fields.
//
//   class LinearSvm final : public ConcreteClassifier<TaskClassifier, LinearSvm, LinearSvmParams,
//                                                     ClassifierKind::linear_svm> {
//     friend ConcreteClassifier;
//     static constexpr const char* kName = "LinearSvm";      // in error messages
//     template <class Archive>
//     static void archive_fields(Archive& ar, LinearSvm& s, unsigned int version);
//     void rebuild();  // after loading: checks the fields, rebuilds what derives from them
//     ...
//   };
#pragma once

#include <string>
#include <utility>

#include <boost/serialization/nvp.hpp>

#include "classifiers/classifier.hpp"

namespace centrist::classifiers {

template <class Base, class Derived, class Params, ClassifierKind Kind>
class ConcreteClassifier : public Base {
 public:
  ClassifierKind kind() const noexcept override { return Kind; }
  const Params& params() const noexcept { return params_; }

  /// An untrained classifier is not saved (std::logic_error); a loaded one
  /// has its shape restored (std::runtime_error below 1) and is rebuilt.
  template <class Archive>
  void serialize(Archive& ar, const unsigned int version) {
    auto& self = static_cast<Derived&>(*this);
    if constexpr (Archive::is_saving::value) this->require_trained((std::string("saving ") + Derived::kName).c_str());
    int num_classes = this->num_classes_;
    int dimension = this->dimension_;
    ar& boost::serialization::make_nvp("params", params_);
    ar& boost::serialization::make_nvp("num_classes", num_classes);
    ar& boost::serialization::make_nvp("dimension", dimension);
    if constexpr (Archive::is_loading::value) this->set_shape(num_classes, dimension);
    Derived::archive_fields(ar, self, version);
    if constexpr (Archive::is_loading::value) self.rebuild();
  }

 protected:
  /// @throws std::invalid_argument for invalid parameters (Params::validate).
  explicit ConcreteClassifier(Params params) : params_(std::move(params)) { params_.validate(); }

  Params params_;
};

}  // namespace centrist::classifiers
