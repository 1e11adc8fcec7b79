#include "classifiers/pipeline/train_params.hpp"

#include <stdexcept>
#include <string>
#include <variant>

#include "core/enum_names.hpp"
#include "core/random.hpp"

namespace centrist::pipeline {

CENTRIST_ENUM_NAMES(EncoderKind, encoder_kind_from_string, "encoder",
                    {EncoderKind::bow, "bow"}, {EncoderKind::pact, "pact"})

classifiers::ClassifierParams default_classifier(EncoderKind encoder) {
  if (encoder == EncoderKind::bow) return classifiers::default_params(classifiers::ClassifierKind::hik_svm);
  // PACT: the paper's RBF SVM is LIBSVM's C-SVC, whose multi-class scheme is
  // one-vs-one (Wu & Rehg's (C, gamma) = (8, 2^-7) were chosen with it), with
  // probability output, as the paper recommends its (C, gamma) "for RBF
  // kernels with probability output" (LIBSVM -b 1). Evidence for both in
  // docs/pact-accuracy.md.
  classifiers::KernelSvmParams svm;
  svm.multiclass.strategy = classifiers::MulticlassStrategy::one_vs_one;
  svm.probability = true;
  return svm;
}

classifiers::ClassifierParams protocol_classifier(classifiers::ClassifierKind kind) {
  classifiers::ClassifierParams p = classifiers::default_params(kind);
  // Each dimension scaled to [-1, 1] before the distance: chosen over raw vectors by
  // `--select nn-scaling=none,unit-range` on the training images of every split
  // (docs/experiments.md); apply_protocol(paper) goes back to raw vectors.
  if (auto* nn = std::get_if<classifiers::NearestNeighborParams>(&p)) nn->scaling = classifiers::FeatureScaling::unit_range;
  return p;
}

void TrainParams::validate() const {
  codebook.validate();
  bow.validate();
  assign.validate();
  pact.validate();
  resolution.validate();
  if (classifier) classifiers::validate(*classifier);
  cv.validate();
  if (auto_C && classifiers::kind_of(classifier_params()) == classifiers::ClassifierKind::nearest_neighbor) {
    throw std::invalid_argument("TrainParams: automatic C with the nearest-neighbour classifier, which has no C");
  }
  for (std::size_t k = 0; k < augment_scales.size(); ++k) {
    const double s = augment_scales[k];
    if (!(s >= 0.1 && s < 1.0))
      throw std::invalid_argument("TrainParams: augment scale " + std::to_string(s) +
                                  " is not in [0.1, 1) (training copies are shrunk copies; larger photos are "
                                  "shrunk to the working resolution anyway)");
    for (std::size_t j = 0; j < k; ++j)
      if (augment_scales[j] == s) throw std::invalid_argument("TrainParams: augment scale " + std::to_string(s) + " given twice");
  }
}

classifiers::ClassifierParams TrainParams::classifier_params(std::size_t dimension) const {
  classifiers::ClassifierParams p = classifier ? *classifier : default_classifier(encoder);
  if (auto* svm = std::get_if<classifiers::KernelSvmParams>(&p);
      svm && rbf_gamma_per_dimension && dimension > 0 && svm->kernel.kind == kernels::KernelKind::rbf) {
    svm->kernel.gamma = 0x1p-7 * 1302.0 / static_cast<double>(dimension);
  }
  return p;
}

classifiers::ClassifierParams resolve_classifier_params(const TrainParams& params, const RowsRef& X,
                                                        const std::vector<int>& labels, int num_classes,
                                                        std::uint64_t seed, classifiers::CvResult* cv,
                                                        Progress& progress) {
  classifiers::ClassifierParams p = params.classifier_params(static_cast<std::size_t>(X.cols()));
  const auto n_fit = static_cast<std::size_t>(X.rows()) * params.samples_per_image();
  p = classifiers::classifier_for_memory(p, params.auto_classifier, n_fit, static_cast<std::size_t>(X.cols()),
                                         params.memory_limit_bytes);
  if (!params.auto_C) return p;
  classifiers::CvParams cvp = params.cv;
  cvp.seed = core::derive_seed(seed, 3);
  classifiers::CvResult r = classifiers::cross_validate(p, X, labels, num_classes, cvp, progress);
  p = r.chosen;
  if (cv) *cv = std::move(r);
  return p;
}

}  // namespace centrist::pipeline
