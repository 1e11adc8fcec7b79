#include "tools/pipeline_options.hpp"

#include <cstdio>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "core/text_format.hpp"

namespace centrist::tools {
using namespace centrist::pipeline;

void add_pipeline_options(CLI::App& c, PipelineOptions& o) {
  c.add_option("--encoder", o.encoder, "bow (bag of visual words) or pact (spatial PACT)")
      ->check(CLI::IsMember({"bow", "pact"}))->capture_default_str();
  c.add_option("--words,-k", o.words, "codebook size K (bow)")->check(CLI::Range(2, 100000))->capture_default_str();
  c.add_option("--kmeans-tolerance", o.kmeans_tolerance,
               "bow: stop k-means when the objective decreases by less than this fraction (default 1e-3)")
      ->check(CLI::Range(0.0, 1.0));
  c.add_option("--kernel", o.kernel, "codebook k-means space: euclidean (the paper) or hik (Wu, Tan & Rehg 2009)")
      ->check(CLI::IsMember({"euclidean", "hik"}))->capture_default_str();
  c.add_option("--sample", o.sample, "fraction of each training image's patches clustered (bow)")
      ->check(CLI::Range(1e-6, 1.0))->capture_default_str();
  c.add_option("--patch", o.patch, "patch side in pixels (bow)")->check(CLI::Range(2, 16))->capture_default_str();
  c.add_option("--step", o.step, "patch grid step in pixels (bow)")->check(CLI::Range(1, 256))->capture_default_str();
  c.add_option("--patch-norm", o.patch_norm, "patch histogram preprocessing: none, l1 or sqrt (default sqrt)")
      ->check(CLI::IsMember({"none", "l1", "sqrt"}));
  c.add_option("--patch-scale", o.patch_scale, "integer total of a normalised patch histogram (default 128)")
      ->check(CLI::Range(1, 4096));
  c.add_option("--min-variance", o.min_variance, "leave out patches whose pixel variance is below (default 5; 0 keeps all)")
      ->check(CLI::Range(0.0, 1e9));
  c.add_option("--levels", o.levels, "spatial pyramid levels 0..L (L = 2: 31 blocks)")->check(CLI::Range(0, 3))->capture_default_str();
  c.add_option("--bow-norm", o.bow_norm, "pyramid normalisation: none, block, level or global (default level)")
      ->check(CLI::IsMember({"none", "block", "level", "global"}));
  c.add_option("--level-weights", o.level_weights, "pyramid level weights: uniform, spm, power2 or libhik (default spm)")
      ->check(CLI::IsMember({"uniform", "spm", "power2", "libhik"}));
  c.add_option("--assign", o.assign, "nearest-codeword search: exact or flann (approximate, for large K)")
      ->check(CLI::IsMember({"exact", "flann"}))->capture_default_str();
  c.add_flag("--sobel", o.sobel, "pact: also describe the Sobel magnitude image (paper: +1.9 points)");
  add_mirror_flags(c, o.mirror);
  c.add_option("--components", o.components, "pact: PCA components per block")->check(CLI::Range(1, 253))->capture_default_str();
  c.add_option("--classifier", o.classifier,
               "hik-svm, kernel-svm (RBF), linear-svm, 1nn, hik-linear (HIK feature map + linear SVM, training "
               "linear in the number of images) or auto (the encoder's exact kernel SVM when its Gram matrix fits "
               "in memory, else hik-linear for bow, linear-svm for pact) (default: hik-svm for bow, kernel-svm for pact)")
      ->check(CLI::IsMember({"hik-svm", "kernel-svm", "linear-svm", "1nn", "hik-linear", "auto"}));
  c.add_option("--C,--c", o.C,
               "SVM cost C: a number (default: the classifier's: HIK 8, RBF 8, linear 2^-5, hik-linear 4) or auto (chosen by "
               "cross-validation on the training set; for RBF also gamma, unless --gamma is given)")
      ->check(c_value_validator());
  c.add_option("--cv-folds", o.cv_folds, "folds of the cross-validation of --C auto")->check(CLI::Range(2, 100))->capture_default_str();
  c.add_option("--gamma", o.gamma, "RBF gamma (default 2^-7 * 1302 / feature length, on [-1, 1]-scaled features)")->check(CLI::Range(1e-12, 1e6));
  add_svm_probability_option(c, o.svm_probability);
  add_image_size_option(c, o.image_size);
  c.add_option("--seed", o.seed, "random seed (splits, patch sample, k-means)")->capture_default_str();
}

void add_augment_scales_option(CLI::App& c, PipelineOptions& o) {
  c.add_option("--augment-scales", o.augment_scales,
               "multi-scale training: also train the classifier on copies of every training image shrunk by these "
               "factors, each in [0.1, 1), comma-separated (e.g. 0.5,0.7,0.85: models that hold up on smaller "
               "photos, about 1 point less at the training size, 4x the classifier's training set; "
               "docs/robustness.md). Default: none")
      ->delimiter(',')
      ->check(CLI::Range(0.1, 0.999999));
}

void add_svm_probability_option(CLI::App& c, std::string& value) {
  c.add_option("--svm-probability", value,
               "kernel (RBF) SVM probability output as LIBSVM -b 1: on or off (default on for pact's SVM). On: pairwise Platt "
               "sigmoids from an internal 5-fold cross-validation, the class of highest coupled probability "
               "(one-vs-one only; about 3.7x the pairwise SVM solves, +45% classifier training time on 15-scene)")
      ->check(CLI::IsMember({"on", "off"}));
}

void apply_svm_probability(TrainParams& params, const std::string& value, bool require_kernel_svm) {
  if (value.empty()) return;
  if (value != "on" && value != "off") {
    throw std::invalid_argument("--svm-probability: expected on or off, got '" + value + "'");
  }
  classifiers::ClassifierParams cp = params.classifier_params();
  auto* svm = std::get_if<classifiers::KernelSvmParams>(&cp);
  if (svm == nullptr) {
    if (require_kernel_svm && value == "on") {
      throw std::invalid_argument("--svm-probability on: the classifier is " + to_string(classifiers::kind_of(cp)) +
                                  "; probability output is for the kernel SVM (kernel-svm, the pact default)");
    }
    return;
  }
  if (value == "on" && svm->multiclass.strategy != classifiers::MulticlassStrategy::one_vs_one) {
    if (require_kernel_svm) {
      throw std::invalid_argument(
          "--svm-probability on: probability output needs the one-vs-one kernel SVM (the pact default, without "
          "--classifier); --classifier kernel-svm is one-vs-rest");
    }
    return;
  }
  svm->probability = value == "on";
  params.classifier = cp;
}

TrainParams to_train_params(const PipelineOptions& o) {
  TrainParams p;
  p.encoder = encoder_kind_from_string(o.encoder);
  p.seed = o.seed;
  p.mirror_training = o.mirror;
  auto& sample = p.codebook.sample;
  sample.dense.patch_size = o.patch;
  sample.dense.step = o.step;
  sample.fraction = o.sample;
  if (!o.patch_norm.empty()) sample.patch.normalization = codebook::patch_normalization_from_string(o.patch_norm);
  if (o.patch_scale > 0) sample.patch.scale = o.patch_scale;
  if (o.min_variance >= 0) sample.patch.min_variance = static_cast<float>(o.min_variance);
  p.codebook.kmeans.k = o.words;
  if (o.kmeans_tolerance >= 0) p.codebook.kmeans.tolerance = o.kmeans_tolerance;
  p.codebook.kmeans.kernel = codebook::codebook_kernel_from_string(o.kernel);
  p.bow.levels = o.levels;
  if (!o.bow_norm.empty()) p.bow.normalization = codebook::bow_normalization_from_string(o.bow_norm);
  if (!o.level_weights.empty()) p.bow.weighting = codebook::level_weighting_from_string(o.level_weights);
  p.assign.method = codebook::assign_method_from_string(o.assign);
  p.pact.levels = o.levels;
  p.pact.sobel = o.sobel;
  p.pact.components = o.components;
  p.resolution = core::ResolutionChoice::parse(o.image_size);
  p.augment_scales = o.augment_scales;

  const std::optional<double> c_value = o.C.empty() ? std::optional<double>(0.0) : parse_c_value(o.C);
  p.auto_C = !c_value.has_value();
  p.cv.folds = o.cv_folds;
  // An explicit gamma stays fixed; --C auto then searches C only.
  if (o.gamma > 0) p.cv.gamma_factors = {1.0};
  p.auto_classifier = o.classifier == "auto";
  if (p.auto_classifier && c_value && *c_value > 0) {
    throw std::invalid_argument("--classifier auto chooses the classifier and keeps its default C: give --C auto or no --C");
  }
  classifiers::ClassifierParams cp =
      o.classifier.empty() || p.auto_classifier
          ? default_classifier(p.encoder)
          : protocol_classifier(classifiers::classifier_kind_from_string(o.classifier));
  std::visit(
      [&](auto& params) {
        using T = std::decay_t<decltype(params)>;
        if constexpr (requires { params.C; }) {
          if (c_value && *c_value > 0) params.C = *c_value;
        }
        if constexpr (std::is_same_v<T, classifiers::KernelSvmParams>) {
          if (o.gamma > 0) {
            params.kernel.gamma = o.gamma;
            p.rbf_gamma_per_dimension = false;
          }
        }
        if constexpr (std::is_same_v<T, classifiers::NearestNeighborParams>) {
          // The paper's 1-NN uses PACT without the block statistics.
          p.pact.block_stats = false;
        }
      },
      cp);
  p.classifier = cp;
  apply_svm_probability(p, o.svm_probability, true);
  p.validate();
  return p;
}

void add_protocol_option(CLI::App& c, std::string& value, bool with_both) {
  std::string help =
      "paper: every setting as the paper states it (no mirror images, native resolution, libHIK's patch "
      "normalisation, LIBSVM one-vs-one with C = 1 for HIK, RBF (8, 2^-7) with probability output, linear "
      "C = 2^-5); default: ours (docs/experiments.md)";
  if (with_both) help += "; both: each configuration under both, side by side with paired per-split differences";
  std::vector<std::string> names{"paper", "default"};
  if (with_both) names.push_back("both");
  c.add_option("--protocol", value, help)->check(CLI::IsMember(names))->capture_default_str();
}

void check_protocol_flags(const CLI::App& c, const std::string& protocol) {
  if (protocol == "default") return;
  static const char* const fixed[] = {"--mirror",        "--no-mirror", "--image-size", "--patch-norm",
                                      "--patch-scale",   "--min-variance", "--bow-norm", "--level-weights",
                                      "--bow-C",         "--C",         "--gamma",      "--svm-probability",
                                      "--augment-scales"};
  for (const char* flag : fixed) {
    const CLI::Option* option = c.get_option_no_throw(flag);
    if (option != nullptr && option->count() > 0) {
      throw CLI::ValidationError("--protocol " + protocol, std::string("the paper's protocol fixes what ") + flag +
                                                               " sets; leave it out or use --protocol default");
    }
  }
}

std::optional<double> parse_c_value(const std::string& text) {
  if (text == "auto") return std::nullopt;
  const std::optional<double> v = core::parse_number(text);
  if (!v || !(*v >= 1e-9 && *v <= 1e9)) {
    throw std::invalid_argument("--C: expected a number in [1e-9, 1e9] or auto, got '" + text + "'");
  }
  return v;
}

CLI::Validator c_value_validator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          parse_c_value(text);
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        return {};
      },
      "NUMBER|auto");
}

std::vector<std::string> cv_table_lines(const classifiers::CvResult& cv) {
  std::vector<std::string> lines;
  const bool gamma = !cv.points.empty() && cv.points.front().gamma > 0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "  %12s%s %10s %10s", "C", gamma ? "        gamma" : "", "mean %", "overall %");
  lines.emplace_back(buf);
  for (std::size_t i = 0; i < cv.points.size(); ++i) {
    const classifiers::CvPoint& p = cv.points[i];
    char g[32] = "";
    if (gamma) std::snprintf(g, sizeof g, " %12.6g", p.gamma);
    std::snprintf(buf, sizeof buf, "%s %12.6g%s %10.2f %10.2f", i == cv.best ? "*" : " ", p.C, g,
                  100.0 * p.mean_per_class_accuracy, 100.0 * p.overall_accuracy);
    lines.emplace_back(buf);
  }
  return lines;
}

}  // namespace centrist::tools
