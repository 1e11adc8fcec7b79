#include "classifiers/classifier_choice.hpp"

#include <variant>

#include "core/errors.hpp"
#include "core/memory.hpp"

namespace centrist::classifiers {
namespace {

bool is_hik(const ClassifierParams& params) noexcept {
  if (std::holds_alternative<HikSvmParams>(params)) return true;
  const auto* svm = std::get_if<KernelSvmParams>(&params);
  return svm != nullptr && svm->kernel.kind == kernels::KernelKind::hik;
}

const MulticlassParams* multiclass_of(const ClassifierParams& params) noexcept {
  if (const auto* p = std::get_if<HikSvmParams>(&params)) return &p->multiclass;
  if (const auto* p = std::get_if<KernelSvmParams>(&params)) return &p->multiclass;
  return nullptr;
}

}  // namespace

std::uint64_t gram_matrix_bytes(std::size_t n) { return core::matrix_bytes(n, n, sizeof(float)); }

bool needs_gram_matrix(const ClassifierParams& params) noexcept {
  return std::holds_alternative<HikSvmParams>(params) || std::holds_alternative<KernelSvmParams>(params);
}

ClassifierParams linear_time_counterpart(const ClassifierParams& exact) {
  const MulticlassParams* multiclass = multiclass_of(exact);
  if (multiclass == nullptr) return exact;
  if (is_hik(exact)) {
    HikLinearSvmParams p;
    p.multiclass = *multiclass;
    return p;
  }
  LinearSvmParams p;
  p.multiclass = *multiclass;
  return p;
}

ClassifierChoice choose_classifier(const ClassifierParams& exact, std::size_t n_train, std::size_t dimension,
                                   std::uint64_t memory_budget) {
  ClassifierChoice c;
  c.gram_bytes = needs_gram_matrix(exact) ? gram_matrix_bytes(n_train) : 0;
  const std::string exact_name = to_string(kind_of(exact));
  if (!needs_gram_matrix(exact) || c.gram_bytes <= memory_budget) {
    c.params = exact;
    c.exact = true;
    c.reason = exact_name + (needs_gram_matrix(exact) ? ": the Gram matrix of " + std::to_string(n_train) +
                                                             " training samples needs " + core::format_bytes(c.gram_bytes) +
                                                             ", within the memory limit of " +
                                                             core::format_bytes(memory_budget)
                                                       : ": needs no Gram matrix");
    return c;
  }
  c.params = linear_time_counterpart(exact);
  const auto* hik = std::get_if<HikLinearSvmParams>(&c.params);
  const std::size_t width = hik != nullptr ? hik->map.width() : 1;
  c.reason = to_string(kind_of(c.params)) + " instead of " + exact_name + ": the Gram matrix of " +
             std::to_string(n_train) + " training samples needs " + core::format_bytes(c.gram_bytes) +
             ", more than the memory limit of " + core::format_bytes(memory_budget) + "; its weights need " +
             core::format_bytes(core::matrix_bytes(dimension, width, sizeof(double))) + " per binary problem";
  return c;
}

void require_gram_fits(const ClassifierParams& params, std::size_t n_train, std::uint64_t memory_limit) {
  if (!needs_gram_matrix(params)) return;
  const std::uint64_t bytes = gram_matrix_bytes(n_train);
  if (bytes <= memory_limit) return;
  const std::string alternative = to_string(kind_of(linear_time_counterpart(params)));
  throw ResourceError(to_string(kind_of(params)) + ": the Gram matrix of " + std::to_string(n_train) +
                          " training samples needs " + core::format_bytes(bytes) + ", more than the memory limit of " +
                          core::format_bytes(memory_limit) + "; use --classifier " + alternative +
                          " (training linear in the number of images) or --classifier auto",
                      bytes, memory_limit);
}

ClassifierParams classifier_for_memory(const ClassifierParams& params, bool automatic, std::size_t n_train,
                                       std::size_t dimension, std::uint64_t memory_limit) {
  const std::uint64_t limit = memory_limit > 0 ? memory_limit : core::available_memory_bytes();
  if (automatic) return choose_classifier(params, n_train, dimension, limit).params;
  require_gram_fits(params, n_train, limit);
  return params;
}

}  // namespace centrist::classifiers
