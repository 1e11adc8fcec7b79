#include "classifiers/any_classifier.hpp"

namespace centrist::classifiers {

ClassifierKind kind_of(const ClassifierParams& params) noexcept {
  switch (params.index()) {
    case 0: return ClassifierKind::hik_svm;
    case 1: return ClassifierKind::kernel_svm;
    case 2: return ClassifierKind::linear_svm;
    case 4: return ClassifierKind::hik_linear;
    default: return ClassifierKind::nearest_neighbor;
  }
}

ClassifierParams default_params(ClassifierKind kind) {
  switch (kind) {
    case ClassifierKind::hik_svm: return HikSvmParams{};
    case ClassifierKind::kernel_svm: return KernelSvmParams{};
    case ClassifierKind::linear_svm: return LinearSvmParams{};
    case ClassifierKind::nearest_neighbor: return NearestNeighborParams{};
    case ClassifierKind::hik_linear: return HikLinearSvmParams{};
  }
  throw std::invalid_argument("default_params: unknown classifier kind");
}

void validate(const ClassifierParams& params) {
  std::visit([](const auto& p) { p.validate(); }, params);
}

AnyClassifier::AnyClassifier(const ClassifierParams& params) {
  std::visit(
      [this](const auto& p) {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, HikSvmParams>) value_ = HikSvm(p);
        else if constexpr (std::is_same_v<P, KernelSvmParams>) value_ = KernelSvm(p);
        else if constexpr (std::is_same_v<P, LinearSvmParams>) value_ = LinearSvm(p);
        else if constexpr (std::is_same_v<P, HikLinearSvmParams>) value_ = HikLinearSvm(p);
        else value_ = NearestNeighbor(p);
      },
      params);
}

AnyClassifier AnyClassifier::train(const ClassifierParams& params, const RowsRef& X, const std::vector<int>& labels,
                                   int num_classes, Progress& progress) {
  AnyClassifier c(params);
  c.get().train(X, labels, num_classes, progress);
  return c;
}

ClassifierKind AnyClassifier::kind() const { return get().kind(); }

Classifier& AnyClassifier::get() {
  return const_cast<Classifier&>(static_cast<const AnyClassifier&>(*this).get());
}

const Classifier& AnyClassifier::get() const {
  const Classifier* c = std::visit(
      [](const auto& v) -> const Classifier* {
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::monostate>) return nullptr;
        else return &v;
      },
      value_);
  if (c == nullptr) throw std::logic_error("AnyClassifier: empty (no classifier)");
  return *c;
}

}  // namespace centrist::classifiers
