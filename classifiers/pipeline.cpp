#include "classifiers/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <tbb/parallel_for.h>

#include "classifiers/kernel_svm.hpp"
#include "classifiers/metrics.hpp"
#include "codebook/cache_sample_patches.hpp"
#include "codebook/kmeans.hpp"
#include "codebook/patch_set.hpp"
#include "core/errors.hpp"
#include "core/image.hpp"
#include "core/random.hpp"

namespace centrist {
classifiers::ClassifierParams default_classifier(EncoderKind encoder) {
  if (encoder == EncoderKind::bow) return classifiers::default_params(classifiers::ClassifierKind::hik_svm);
  // PACT: the paper's RBF SVM is LIBSVM's C-SVC, whose multi-class scheme is
  // one-vs-one (Wu & Rehg's (C, gamma) = (8, 2^-7) were chosen with it).
  // Measured on 15-scene (docs/pact-accuracy.md), one-vs-one gains 0.5 point
  // at L = 2, 0.6 with Sobel and 1 to 6 points at L = 0 over one-vs-rest.
  // With probability output, as the paper recommends its (C, gamma) "for RBF
  // kernels with probability output" (LIBSVM -b 1): 5 splits, mirrored
  // training images, pact-rbf 84.29 -> 84.46, Sobel 86.08 -> 86.31, L = 0
  // 73.38 -> 74.03, for +45% classifier training time.
  classifiers::KernelSvmParams svm;
  svm.multiclass.strategy = classifiers::MulticlassStrategy::one_vs_one;
  svm.probability = true;
  return svm;
}

void TrainParams::validate() const {
  codebook.validate();
  bow.validate();
  assign.validate();
  pact.validate();
  if (classifier) classifiers::validate(*classifier);
  cv.validate();
  if (auto_C && classifiers::kind_of(classifier_params()) == classifiers::ClassifierKind::nearest_neighbor) {
    throw std::invalid_argument("TrainParams: automatic C with the nearest-neighbour classifier, which has no C");
  }
}

classifiers::ClassifierParams resolve_classifier_params(const TrainParams& params, const RowsRef& X,
                                                        const std::vector<int>& labels, int num_classes,
                                                        std::uint64_t seed, classifiers::CvResult* cv,
                                                        Progress& progress) {
  classifiers::ClassifierParams p = params.classifier_params(static_cast<std::size_t>(X.cols()));
  const auto n_fit = static_cast<std::size_t>(X.rows()) * (params.mirror_training ? 2 : 1);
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

classifiers::ClassifierParams TrainParams::classifier_params(std::size_t dimension) const {
  classifiers::ClassifierParams p = classifier ? *classifier : default_classifier(encoder);
  if (auto* svm = std::get_if<classifiers::KernelSvmParams>(&p);
      svm && rbf_gamma_per_dimension && dimension > 0 && svm->kernel.kind == kernels::KernelKind::rbf) {
    svm->kernel.gamma = 0x1p-7 * 1302.0 / static_cast<double>(dimension);
  }
  return p;
}

namespace {

// The left-right mirror image (what mirror_training adds to the training set).
cv::Mat1b mirror_image(const cv::Mat1b& gray) {
  cv::Mat1b mirror;
  cv::flip(gray, mirror, 1);
  return mirror;
}

}  // namespace

LoadOptions load_options_for(const TrainParams& params) {
  LoadOptions load;
  load.descriptors = params.encoder == EncoderKind::bow;
  load.mirrored = load.descriptors && params.mirror_training;
  load.gray = params.encoder == EncoderKind::pact;
  load.min_side = load.gray ? core::pact_min_image_side(params.pact.levels) : 18;
  return load;
}

std::size_t LoadedImages::usable_count() const {
  return static_cast<std::size_t>(std::count(usable.begin(), usable.end(), true));
}

std::vector<std::size_t> LoadedImages::packed_rows(const std::vector<std::size_t>& images) const {
  std::vector<std::size_t> rows;
  rows.reserve(images.size());
  for (std::size_t i : images) rows.push_back(packed_index.at(i));
  return rows;
}

std::vector<std::size_t> LoadedImages::usable_only(const std::vector<std::size_t>& indices) const {
  std::vector<std::size_t> out;
  out.reserve(indices.size());
  for (std::size_t i : indices)
    if (usable.at(i)) out.push_back(i);
  return out;
}

LoadedImages load_images(const core::Dataset& data, const LoadOptions& options, const core::DenseParams& dense,
                         Progress& progress) {
  dense.validate();
  const std::size_t n = data.images.size();
  LoadedImages loaded;
  loaded.data = data;
  loaded.dense = dense;
  loaded.usable.assign(n, false);
  loaded.packed_index.assign(n, 0);
  if (options.gray) loaded.gray.resize(n);
  const bool mirrored = options.descriptors && options.mirrored;
  std::vector<codebook::PackedDescriptors> packed(options.descriptors ? n : 0);
  std::vector<codebook::PackedDescriptors> mirrored_packed(mirrored ? n : 0);
  std::vector<std::string> errors(n);
  const int min_side = std::max(options.min_side, dense.patch_size + 2);
  {
    ProgressTask task(progress, "loading images", n);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      try {
        cv::Mat1b gray = core::load_gray(data.images[i].path, min_side);
        if (options.descriptors) packed[i].append(core::dense_centrist(gray, dense));
        if (mirrored) mirrored_packed[i].append(core::dense_centrist(mirror_image(gray), dense));
        if (options.gray) loaded.gray[i] = std::move(gray);
      } catch (const InputError& e) {
        errors[i] = e.what();
      }
      task.advance();
    });
  }
  // One allocation for the whole store: growing it image by image copied
  // the ~660 MB of 15-scene several times over (a fifth of a BoW run's
  // loading time went to memmove and page faults).
  const auto reserve_for = [n](codebook::PackedDescriptors& store, const std::vector<codebook::PackedDescriptors>& parts) {
    std::size_t patches = 0;
    std::size_t entries = 0;
    for (const auto& p : parts) {
      patches += p.patch_count();
      entries += p.entries().size();
    }
    store.reserve(n, patches, entries);
  };
  if (options.descriptors) reserve_for(loaded.descriptors, packed);
  if (mirrored) reserve_for(loaded.mirrored_descriptors, mirrored_packed);
  std::vector<std::size_t> usable_per_class(data.class_names.size(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!errors[i].empty()) {
      loaded.failures.push_back(std::move(errors[i]));
      continue;
    }
    loaded.usable[i] = true;
    ++usable_per_class[static_cast<std::size_t>(data.images[i].label)];
    if (options.descriptors) {
      loaded.packed_index[i] = loaded.descriptors.image_count();
      loaded.descriptors.append(packed[i]);
      packed[i] = codebook::PackedDescriptors();
    }
    if (mirrored) {
      loaded.mirrored_descriptors.append(mirrored_packed[i]);
      mirrored_packed[i] = codebook::PackedDescriptors();
    }
  }
  for (std::size_t c = 0; c < usable_per_class.size(); ++c) {
    if (usable_per_class[c] == 0) {
      throw InputError(data.root / data.class_names[c], "class has no readable image (" +
                                                            std::to_string(data.class_counts()[c]) +
                                                            " files, none could be used)");
    }
  }
  return loaded;
}

codebook::Codebook train_codebook_on(const LoadedImages& loaded, const std::vector<std::size_t>& images,
                                     const codebook::CodebookTrainingParams& params, Progress& progress) {
  params.validate();
  if (loaded.descriptors.empty()) throw std::invalid_argument("train_codebook_on: images were loaded without descriptors");
  codebook::KMeansResult result =
      codebook::train_codebook_packed(loaded.descriptors, loaded.packed_rows(images), params, progress);
  result.codebook.set_dense_params(params.sample.dense);
  return std::move(result.codebook);
}

RowMatrixXf bow_features(const codebook::BowEncoder& encoder, const LoadedImages& loaded, Progress& progress) {
  return encoder.encode_all(loaded.descriptors, progress);
}

RowMatrixXf bow_features(const codebook::BowEncoder& encoder, const LoadedImages& loaded,
                         const std::vector<std::size_t>& images, Progress& progress) {
  return encoder.encode_images(loaded.descriptors, loaded.packed_rows(images), progress);
}

RowMatrixXf mirrored_bow_features(const codebook::BowEncoder& encoder, const LoadedImages& loaded,
                                  const std::vector<std::size_t>& images, Progress& progress) {
  if (loaded.mirrored_descriptors.image_count() != loaded.descriptors.image_count()) {
    throw std::invalid_argument("mirrored_bow_features: images were loaded without mirror images (LoadOptions::mirrored)");
  }
  return encoder.encode_images(loaded.mirrored_descriptors, loaded.packed_rows(images), progress);
}

core::SpatialPact train_pact_on(const LoadedImages& loaded, const std::vector<std::size_t>& candidates,
                                const core::PactParams& params, Progress& progress) {
  if (loaded.gray.empty()) throw std::invalid_argument("train_pact_on: images were loaded without gray images");
  const std::vector<std::size_t> chosen = core::pca_training_indices(
      loaded.data, loaded.usable_only(candidates), static_cast<std::size_t>(params.pca_images_per_class));
  std::vector<cv::Mat1b> images;
  images.reserve(chosen.size());
  for (std::size_t i : chosen) images.push_back(loaded.gray[i]);
  return core::SpatialPact::train(images, params, progress);
}

RowMatrixXf pact_features(const core::SpatialPact& pact, const LoadedImages& loaded,
                          const std::vector<std::size_t>& images, Progress& progress) {
  std::vector<cv::Mat1b> gray;
  gray.reserve(images.size());
  for (std::size_t i : images) gray.push_back(loaded.gray.at(i));
  return pact.describe_all(gray, progress);
}

RowMatrixXf mirrored_pact_features(const core::SpatialPact& pact, const LoadedImages& loaded,
                                   const std::vector<std::size_t>& images, Progress& progress) {
  std::vector<cv::Mat1b> gray(images.size());
  tbb::parallel_for(std::size_t{0}, images.size(), [&](std::size_t k) { gray[k] = mirror_image(loaded.gray.at(images[k])); });
  return pact.describe_all(gray, progress);
}

PactBlockCache pact_block_cache(const LoadedImages& loaded, int levels, bool sobel, bool mirrored, Progress& progress) {
  if (loaded.gray.empty()) throw std::invalid_argument("pact_block_cache: images were loaded without gray images");
  PactBlockCache cache;
  cache.levels = levels;
  cache.sobel = sobel;
  const std::size_t n = loaded.gray.size();
  cache.original.resize(n);
  if (mirrored) cache.mirrored.resize(n);
  ProgressTask task(progress, "PACT: blocks of every image", n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    if (loaded.usable[i]) {
      cache.original[i] = core::pact_image_blocks(loaded.gray[i], levels, sobel);
      if (mirrored) cache.mirrored[i] = core::pact_image_blocks(mirror_image(loaded.gray[i]), levels, sobel);
    }
    task.advance();
  });
  return cache;
}

namespace {

void check_cache(const PactBlockCache& cache, const core::PactParams& params, const char* where) {
  if (cache.levels != params.levels || (params.sobel && !cache.sobel)) {
    throw std::invalid_argument(std::string(where) + ": the block cache is for L = " + std::to_string(cache.levels) +
                                (cache.sobel ? " with Sobel" : "") + ", the encoder for L = " +
                                std::to_string(params.levels) + (params.sobel ? " with Sobel" : ""));
  }
}

}  // namespace

core::SpatialPact train_pact_on(const PactBlockCache& cache, const LoadedImages& loaded,
                                const std::vector<std::size_t>& candidates, const core::PactParams& params,
                                Progress& progress) {
  check_cache(cache, params, "train_pact_on");
  const std::vector<std::size_t> chosen = core::pca_training_indices(
      loaded.data, loaded.usable_only(candidates), static_cast<std::size_t>(params.pca_images_per_class));
  std::vector<const core::PactImageBlocks*> blocks;
  blocks.reserve(chosen.size());
  for (std::size_t i : chosen) blocks.push_back(&cache.original.at(i));
  return core::SpatialPact::train_from_blocks(blocks, params, progress);
}

RowMatrixXf pact_features(const core::SpatialPact& pact, const PactBlockCache& cache,
                          const std::vector<std::size_t>& images, bool mirrored, Progress& progress) {
  check_cache(cache, pact.params(), "pact_features");
  if (mirrored && cache.mirrored.size() != cache.original.size()) {
    throw std::invalid_argument("pact_features: the block cache has no mirror images");
  }
  const std::vector<core::PactImageBlocks>& source = mirrored ? cache.mirrored : cache.original;
  std::vector<const core::PactImageBlocks*> blocks;
  blocks.reserve(images.size());
  for (std::size_t i : images) blocks.push_back(&source.at(i));
  return pact.describe_all_blocks(blocks, progress);
}

RowMatrixXf stack_rows(const RowMatrixXf& top, const RowMatrixXf& bottom) {
  if (top.cols() != bottom.cols()) throw std::invalid_argument("stack_rows: widths differ");
  RowMatrixXf out(top.rows() + bottom.rows(), top.cols());
  out.topRows(top.rows()) = top;
  out.bottomRows(bottom.rows()) = bottom;
  return out;
}

RowMatrixXf select_rows(const RowMatrixXf& X, const std::vector<std::size_t>& rows) {
  RowMatrixXf out(static_cast<Eigen::Index>(rows.size()), X.cols());
  for (std::size_t r = 0; r < rows.size(); ++r) out.row(static_cast<Eigen::Index>(r)) = X.row(static_cast<Eigen::Index>(rows[r]));
  return out;
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

std::vector<int> twice(const std::vector<int>& labels) {
  std::vector<int> out(labels);
  out.insert(out.end(), labels.begin(), labels.end());
  return out;
}

std::string utc_timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

Model train_model(const LoadedImages& loaded, const std::vector<std::size_t>& train_all, const TrainParams& params,
                  ModelProvenance provenance, Progress& progress, classifiers::CvResult* cv) {
  params.validate();
  const std::vector<std::size_t> train = loaded.usable_only(train_all);
  std::vector<int> labels;
  labels.reserve(train.size());
  for (std::size_t i : train) labels.push_back(loaded.data.images[i].label);
  const int classes = static_cast<int>(loaded.data.class_names.size());
  provenance.training_images = train.size();
  provenance.skipped_images = train_all.size() - train.size();
  provenance.seed = params.seed;
  provenance.library_version = core::library_version();
  provenance.created = utc_timestamp();

  auto t = std::chrono::steady_clock::now();
  RowMatrixXf X;
  RowMatrixXf X_mirrored;  // rows in the order of X (with mirror_training)
  std::optional<codebook::BowEncoder> bow;
  core::SpatialPact pact;
  if (params.encoder == EncoderKind::bow) {
    codebook::CodebookTrainingParams cp = params.codebook;
    cp.sample.seed = core::derive_seed(params.seed, 1);
    cp.kmeans.seed = core::derive_seed(params.seed, 2);
    cp.sample.dense = loaded.dense;
    codebook::Codebook words = train_codebook_on(loaded, train, cp, progress);
    provenance.stage_seconds["codebook"] = seconds_since(t);
    t = std::chrono::steady_clock::now();
    bow.emplace(words, params.bow, params.assign);
    X = bow_features(*bow, loaded, train, progress);
    if (params.mirror_training) X_mirrored = mirrored_bow_features(*bow, loaded, train, progress);
  } else {
    pact = train_pact_on(loaded, train, params.pact, progress);
    provenance.stage_seconds["pca"] = seconds_since(t);
    t = std::chrono::steady_clock::now();
    X = pact_features(pact, loaded, train, progress);
    if (params.mirror_training) X_mirrored = mirrored_pact_features(pact, loaded, train, progress);
  }
  provenance.stage_seconds["encode"] = seconds_since(t);
  t = std::chrono::steady_clock::now();

  // Cross-validation on the originals: with the mirror images in the folds,
  // an image's mirror would sit on the other side of the split.
  const classifiers::ClassifierParams cp = resolve_classifier_params(params, X, labels, classes, params.seed, cv, progress);
  if (params.auto_C) {
    provenance.stage_seconds["cross-validation"] = seconds_since(t);
    t = std::chrono::steady_clock::now();
  }
  classifiers::AnyClassifier classifier =
      params.mirror_training
          ? classifiers::AnyClassifier::train(cp, stack_rows(X, X_mirrored), twice(labels), classes, progress)
          : classifiers::AnyClassifier::train(cp, X, labels, classes, progress);
  provenance.stage_seconds["classifier"] = seconds_since(t);
  const std::vector<int> predicted = classifier.get().predict_all(X);
  provenance.training_accuracy = classifiers::ConfusionMatrix(labels, predicted, classes).mean_per_class_accuracy();

  if (params.encoder == EncoderKind::bow) {
    return Model::bag_of_words(std::move(*bow), std::move(classifier), loaded.data.class_names, std::move(provenance));
  }
  return Model::spatial_pact(std::move(pact), std::move(classifier), loaded.data.class_names, std::move(provenance));
}

}  // namespace centrist
