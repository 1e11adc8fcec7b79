// The deployable model: everything prediction needs in one file — the
// dense-grid and pyramid parameters, the encoder (a visual-word codebook, or
// a spatial PACT basis), the classifier, the class names and how the model
// was trained. This is the public deployment API; the `centrist predict`
// command uses exactly these calls.
//
//   #include "classifiers/pipeline/model.hpp"
//   const centrist::Model model = centrist::Model::load("scene15.cnt");
//   const centrist::Prediction p = model.predict(cv::imread("beach.jpg"));
//   std::cout << p.class_name << " " << p.score << "\n";
//   auto many = model.predict(images);          // parallel over images (TBB)
//
// Any image OpenCV holds is accepted (8/16-bit or float, gray, colour or
// alpha), at any size: it goes through core::prepare_image with the model's
// image_params(), the same path its training images took: 8-bit gray, then
// the model's working resolution (resolution()). Images that cannot be used
// (empty, unsupported type, smaller than the encoder needs) throw InputError.
// Files (predict_file) are read with core::read_image, which also applies
// their EXIF orientation.
//
// File: core/model_file.hpp container of kind "model" (magic, format
// version, CRC-checked payload) holding a Boost archive of the Model
// (BOOST_CLASS_VERSION on every archived type). Loading checks that the parts
// fit together (classifier input dimension = encoder output, classes =
// class names) and throws ModelFileError naming the file otherwise.
// A model loads back to bit-identical scores.
//
// Cost of one prediction: the encoder (bag of words: dense CENTRIST + nearest
// codewords, ~1 ms for a 15-scene image; PACT: ~0.3 ms) plus the classifier
// (HIK SVM with the fast exact evaluation: O(d log n_sv), tens of us).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "classifiers/any_classifier.hpp"
#include "classifiers/pipeline/encoder_kind.hpp"
#include "codebook/bow_encoder.hpp"
#include "core/image_input.hpp"
#include "core/model_file.hpp"
#include "core/spatial_pact.hpp"

namespace centrist::pipeline {

/// The model-file kind of a saved Model.
inline constexpr std::string_view kModelKind = "model";

/// How a model was made: shown by `centrist model info`, kept for
/// reproducibility.
struct ModelProvenance {
  std::string data_path;           ///< dataset folder trained on
  std::uint64_t training_images = 0;
  std::uint64_t skipped_images = 0;  ///< unreadable images left out
  std::uint64_t train_per_class = 0;  ///< 0: every image of the dataset
  std::uint64_t seed = 0;
  std::string library_version;
  std::string created;             ///< UTC, ISO 8601
  double training_accuracy = 0.0;  ///< mean per-class accuracy on the training images
  bool mirror_training = false;    ///< the classifier also saw the training images' mirror images
  std::string image_size = "native";  ///< how the working resolution was chosen (TrainParams::resolution)
  std::vector<double> augment_scales;  ///< the shrunk training copies (TrainParams::augment_scales; empty: none)
  std::map<std::string, double> stage_seconds;  ///< time per training stage
  bool operator==(const ModelProvenance&) const = default;
};

struct Prediction {
  int label = -1;
  std::string class_name;
  float score = 0.0f;         ///< scores[label]
  std::vector<float> scores;  ///< one per class (larger: more likely)
};

class Model {
 public:
  /// An empty model; predicting with or saving it throws std::logic_error.
  Model() = default;

  /// A bag-of-words model. @throws std::invalid_argument when the parts do not fit.
  static Model bag_of_words(codebook::BowEncoder encoder, classifiers::AnyClassifier classifier,
                            std::vector<std::string> class_names, ModelProvenance provenance);
  /// The working resolution is the codebook's (Codebook::resolution()).
  /// A spatial PACT model whose images are described at `resolution`.
  /// @throws std::invalid_argument when the parts do not fit.
  static Model spatial_pact(core::SpatialPact encoder, classifiers::AnyClassifier classifier,
                            std::vector<std::string> class_names, ModelProvenance provenance,
                            core::WorkingResolution resolution = {});

  /// @throws ModelFileError naming the file when it is missing, truncated,
  ///         corrupt, of another kind, from a newer version, or inconsistent.
  static Model load(const std::filesystem::path& file);
  /// The same from the bytes of a model file; `name` is used in errors.
  static Model from_bytes(std::string_view bytes, const std::filesystem::path& name);
  /// Writes atomically (temporary file + rename).
  /// @throws std::logic_error for an empty model; InputError when the file cannot be written.
  void save(const std::filesystem::path& file, core::ArchiveFormat archive = core::ArchiveFormat::binary) const;
  /// The bytes save() would write (for pickling, network transfer); from_bytes reads them back.
  /// @throws std::logic_error for an empty model.
  std::string to_bytes(core::ArchiveFormat archive = core::ArchiveFormat::binary) const;

  bool empty() const noexcept { return class_names_.empty(); }
  EncoderKind encoder() const noexcept { return encoder_; }
  const std::vector<std::string>& class_names() const noexcept { return class_names_; }
  int num_classes() const noexcept { return static_cast<int>(class_names_.size()); }
  std::size_t feature_dimension() const;
  const ModelProvenance& provenance() const noexcept { return provenance_; }
  const classifiers::AnyClassifier& classifier() const noexcept { return classifier_; }
  /// The bag-of-words encoder (nullptr for a PACT model).
  const codebook::BowEncoder* bow() const noexcept { return bow_ ? &*bow_ : nullptr; }
  /// The PACT encoder (nullptr for a bag-of-words model).
  const core::SpatialPact* pact() const noexcept { return pact_.trained() ? &pact_ : nullptr; }
  /// Smallest image side the encoder accepts (at the working resolution).
  int min_image_side() const;
  /// The working resolution images are brought to (native for files of version 0).
  const core::WorkingResolution& resolution() const noexcept { return resolution_; }
  /// How every image is read for this model: the working resolution and the smallest side.
  core::ImageParams image_params() const;

  /// Feature vector of one image (prepared as image_params() says).
  std::vector<float> features(const cv::Mat& image) const;
  /// Feature vector of an image already prepared (8-bit gray at the working resolution).
  std::vector<float> features_prepared(const cv::Mat1b& gray) const;
  Prediction predict(const cv::Mat& image) const;
  /// Reads the file (core::read_image, EXIF orientation applied) and predicts it.
  /// @throws InputError naming the file.
  Prediction predict_file(const std::filesystem::path& file) const;
  /// Predictions of many images, in parallel; the same as predict() on each.
  std::vector<Prediction> predict(const std::vector<cv::Mat>& images) const;
  /// Prediction from a feature vector of feature_dimension() floats.
  Prediction predict_features(const float* features) const;

  template <class Archive>
  void serialize(Archive& ar, unsigned int version);

 private:
  void check_consistent() const;  // throws std::invalid_argument

  EncoderKind encoder_ = EncoderKind::bow;
  std::vector<std::string> class_names_;
  std::optional<codebook::BowEncoder> bow_;
  core::SpatialPact pact_;
  classifiers::AnyClassifier classifier_;
  ModelProvenance provenance_;
  core::WorkingResolution resolution_;
};

}  // namespace centrist::pipeline

namespace centrist {
// The deployment API's short names: centrist::Model, centrist::Prediction.
using pipeline::Model;
using pipeline::ModelProvenance;
using pipeline::Prediction;
}  // namespace centrist

// 1: mirror_training, image_size. 2: augment_scales.
BOOST_CLASS_VERSION(centrist::pipeline::ModelProvenance, 2)
// 1: the working resolution.
BOOST_CLASS_VERSION(centrist::pipeline::Model, 1)
