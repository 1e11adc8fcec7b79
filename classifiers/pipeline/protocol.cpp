#include "classifiers/pipeline/protocol.hpp"

#include <stdexcept>
#include <type_traits>
#include <variant>

#include "core/enum_names.hpp"

namespace centrist::pipeline {

CENTRIST_ENUM_NAMES(Protocol, protocol_from_string, "protocol",
                    {Protocol::paper, "paper"}, {Protocol::standard, "default"})

namespace {

// LIBSVM's multi-class scheme and the paper's fixed values per classifier.
void paper_classifier(EncoderKind encoder, classifiers::ClassifierParams& cp) {
  using classifiers::MulticlassStrategy;
  if (std::holds_alternative<classifiers::LinearSvmParams>(cp)) {
    // LIBSVM's linear kernel (-t 0 -c 2^-5): its C-SVC, whose bias is not
    // regularised, where LinearSvm (LIBLINEAR's solver) regularises it.
    classifiers::KernelSvmParams libsvm_linear;
    libsvm_linear.kernel = kernels::KernelParams{kernels::KernelKind::linear, 0.0};
    libsvm_linear.C = 0x1p-5;
    libsvm_linear.scaling = classifiers::FeatureScaling::unit_range;
    libsvm_linear.multiclass.strategy = MulticlassStrategy::one_vs_one;
    cp = libsvm_linear;
    return;
  }
  std::visit(
      [encoder](auto& q) {
        using T = std::decay_t<decltype(q)>;
        if constexpr (std::is_same_v<T, classifiers::HikSvmParams>) {
          q.C = 1.0;  // LIBSVM's default -c 1
          q.multiclass.strategy = MulticlassStrategy::one_vs_one;
        } else if constexpr (std::is_same_v<T, classifiers::KernelSvmParams>) {
          q.C = 8.0;
          q.kernel = kernels::KernelParams{kernels::KernelKind::rbf, 0x1p-7};
          q.scaling = classifiers::FeatureScaling::unit_range;
          q.multiclass.strategy = MulticlassStrategy::one_vs_one;
          q.probability = encoder == EncoderKind::pact;  // "with probability output" (paper IV-C)
        } else if constexpr (std::is_same_v<T, classifiers::NearestNeighborParams>) {
          q = classifiers::NearestNeighborParams{};  // Euclidean on the raw PACT vectors
        }
      },
      cp);
}

}  // namespace

void apply_protocol(Protocol protocol, TrainParams& p) {
  if (protocol == Protocol::standard) return;
  p.mirror_training = false;
  p.augment_scales.clear();
  p.resolution = core::ResolutionChoice::parse("native");
  p.auto_C = false;
  p.rbf_gamma_per_dimension = false;
  auto& patch = p.codebook.sample.patch;
  patch.normalization = codebook::PatchNormalization::l1;
  patch.scale = 128;
  patch.min_variance = 5.0f;
  p.bow.normalization = codebook::BowNormalization::none;
  p.bow.weighting = codebook::LevelWeighting::libhik;
  classifiers::ClassifierParams cp = p.classifier_params();
  paper_classifier(p.encoder, cp);
  p.classifier = cp;
}

}  // namespace centrist::pipeline
