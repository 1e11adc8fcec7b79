#include "classifiers/pipeline/model.hpp"

#include <algorithm>
#include <stdexcept>

#include <boost/serialization/map.hpp>
#include <boost/serialization/optional.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/vector.hpp>
#include <tbb/parallel_for.h>

#include "classifiers/archive.hpp"
#include "core/image.hpp"
#include "core/pact_levels.hpp"

namespace boost::serialization {

// Enumerations are archived by name, so text/xml files stay readable and a
// reordered enum cannot silently change a model's meaning.
using centrist::classifiers::detail::archive_enum;

template <class Archive>
void serialize(Archive& ar, centrist::codebook::BowParams& p, const unsigned int /*version*/) {
  ar& make_nvp("levels", p.levels);
  archive_enum(ar, "normalization", p.normalization, centrist::codebook::bow_normalization_from_string);
  archive_enum(ar, "weighting", p.weighting, centrist::codebook::level_weighting_from_string);
}

template <class Archive>
void serialize(Archive& ar, centrist::codebook::AssignOptions& o, const unsigned int /*version*/) {
  archive_enum(ar, "method", o.method, centrist::codebook::assign_method_from_string);
  CENTRIST_ARCHIVE_FIELDS(ar, o, (checks)(branching)(candidates));
}

template <class Archive>
void serialize(Archive& ar, centrist::pipeline::ModelProvenance& p, const unsigned int version) {
  CENTRIST_ARCHIVE_FIELDS(ar, p,
                          (data_path)(training_images)(skipped_images)(train_per_class)(seed)(library_version)(created)
                          (training_accuracy)(stage_seconds));
  if (version >= 1) {
    CENTRIST_ARCHIVE_FIELDS(ar, p, (mirror_training)(image_size));
  }
  if (version >= 2) ar& make_nvp("augment_scales", p.augment_scales);
}

}  // namespace boost::serialization

BOOST_CLASS_VERSION(centrist::codebook::BowParams, 0)
BOOST_CLASS_VERSION(centrist::codebook::AssignOptions, 0)

namespace centrist::pipeline {

Model Model::bag_of_words(codebook::BowEncoder encoder, classifiers::AnyClassifier classifier,
                          std::vector<std::string> class_names, ModelProvenance provenance) {
  Model m;
  m.encoder_ = EncoderKind::bow;
  m.resolution_ = encoder.codebook().resolution();
  m.bow_.emplace(std::move(encoder));
  m.classifier_ = std::move(classifier);
  m.class_names_ = std::move(class_names);
  m.provenance_ = std::move(provenance);
  m.check_consistent();
  return m;
}

Model Model::spatial_pact(core::SpatialPact encoder, classifiers::AnyClassifier classifier,
                          std::vector<std::string> class_names, ModelProvenance provenance,
                          core::WorkingResolution resolution) {
  Model m;
  m.resolution_ = resolution;
  m.encoder_ = EncoderKind::pact;
  m.pact_ = std::move(encoder);
  m.classifier_ = std::move(classifier);
  m.class_names_ = std::move(class_names);
  m.provenance_ = std::move(provenance);
  m.check_consistent();
  return m;
}

void Model::check_consistent() const {
  if (class_names_.size() < 2) throw std::invalid_argument("Model: needs at least two classes");
  if (!classifier_.trained()) throw std::invalid_argument("Model: the classifier is not trained");
  const classifiers::Classifier& c = classifier_.get();
  if (c.num_classes() != num_classes()) {
    throw std::invalid_argument("Model: classifier has " + std::to_string(c.num_classes()) + " classes but " +
                                std::to_string(class_names_.size()) + " class names are given");
  }
  if (encoder_ == EncoderKind::bow && !bow_) throw std::invalid_argument("Model: bag-of-words model without codebook");
  if (encoder_ == EncoderKind::pact && !pact_.trained()) throw std::invalid_argument("Model: PACT model without basis");
  if (bow_ && bow_->codebook().resolution() != resolution_) {
    throw std::invalid_argument("Model: working resolution " + std::to_string(resolution_.side) +
                                " px differs from its codebook's " + std::to_string(bow_->codebook().resolution().side));
  }
  if (static_cast<std::size_t>(c.dimension()) != feature_dimension()) {
    throw std::invalid_argument("Model: classifier expects " + std::to_string(c.dimension()) +
                                "-dimensional features, the encoder gives " + std::to_string(feature_dimension()) +
                                (encoder_ == EncoderKind::bow
                                     ? " (codebook of " + std::to_string(bow_->words()) + " words)"
                                     : std::string()));
  }
}

std::size_t Model::feature_dimension() const {
  if (encoder_ == EncoderKind::bow) return bow_ ? bow_->dimension() : 0;
  return pact_.trained() ? static_cast<std::size_t>(pact_.dimension()) : 0;
}

int Model::min_image_side() const {
  if (encoder_ == EncoderKind::pact) return core::pact_min_image_side(pact_.params().levels);
  return core::min_image_side(bow_ ? bow_->codebook().dense_params() : core::DenseParams{});
}

core::ImageParams Model::image_params() const { return {resolution_, min_image_side()}; }

std::vector<float> Model::features_prepared(const cv::Mat1b& gray) const {
  if (empty()) throw std::logic_error("Model::features: empty model");
  if (encoder_ == EncoderKind::bow) return bow_->encode_image(gray);
  return pact_.describe(gray);
}

std::vector<float> Model::features(const cv::Mat& image) const {
  if (empty()) throw std::logic_error("Model::features: empty model");
  return features_prepared(core::prepare_image(image, image_params(), "image"));
}

Prediction Model::predict_features(const float* features) const {
  if (empty()) throw std::logic_error("Model::predict: empty model");
  Prediction p;
  p.scores.resize(class_names_.size());
  classifier_.get().scores(features, p.scores.data());
  p.label = 0;
  for (int c = 1; c < num_classes(); ++c)
    if (p.scores[static_cast<std::size_t>(c)] > p.scores[static_cast<std::size_t>(p.label)]) p.label = c;
  p.score = p.scores[static_cast<std::size_t>(p.label)];
  p.class_name = class_names_[static_cast<std::size_t>(p.label)];
  return p;
}

Prediction Model::predict(const cv::Mat& image) const {
  const std::vector<float> f = features(image);
  return predict_features(f.data());
}

Prediction Model::predict_file(const std::filesystem::path& file) const {
  if (empty()) throw std::logic_error("Model::predict: empty model");
  const std::vector<float> f = features_prepared(core::read_image(file, image_params()));
  return predict_features(f.data());
}

std::vector<Prediction> Model::predict(const std::vector<cv::Mat>& images) const {
  std::vector<Prediction> out(images.size());
  tbb::parallel_for(std::size_t{0}, images.size(), [&](std::size_t i) { out[i] = predict(images[i]); });
  return out;
}

void Model::save(const std::filesystem::path& file, core::ArchiveFormat archive) const {
  if (empty()) throw std::logic_error("Model::save: empty model");
  core::save_object(file, kModelKind, *this, archive);
}

std::string Model::to_bytes(core::ArchiveFormat archive) const {
  if (empty()) throw std::logic_error("Model::to_bytes: empty model");
  return core::pack_model_file(kModelKind, archive, core::serialize_to_string(*this, archive));
}

Model Model::load(const std::filesystem::path& file) {
  const core::LargeVector<char> bytes = core::read_model_bytes(file);
  return from_bytes(std::string_view(bytes.data(), bytes.size()), file);
}

Model Model::from_bytes(std::string_view bytes, const std::filesystem::path& file) {
  std::string_view payload;
  const core::FileHeader header = core::unpack_model_file(bytes, file, kModelKind, payload);
  Model m;
  try {
    m = core::deserialize_from_string<Model>(payload, header.archive);
  } catch (const std::exception& e) {
    // The checksum matched: an incompatible writer or an unknown class version.
    throw ModelFileError(file, std::string("cannot decode the model (") + e.what() + ")");
  }
  try {
    m.check_consistent();
  } catch (const std::invalid_argument& e) {
    throw ModelFileError(file, std::string("inconsistent model: ") + e.what());
  }
  return m;
}

template <class Archive>
void Model::serialize(Archive& ar, unsigned int version) {
  using boost::serialization::make_nvp;
  std::string encoder = to_string(encoder_);
  ar& make_nvp("encoder", encoder);
  if constexpr (Archive::is_loading::value) encoder_ = encoder_kind_from_string(encoder);
  ar& make_nvp("class_names", class_names_);
  if (encoder_ == EncoderKind::bow) {
    codebook::Codebook words;
    codebook::BowParams params;
    codebook::AssignOptions assign;
    if constexpr (Archive::is_saving::value) {
      words = bow_->codebook();
      params = bow_->params();
      assign = bow_->assign_options();
    }
    core::archive_named(ar, "codebook", words, "bow", params, "assign", assign);
    if constexpr (Archive::is_loading::value) bow_.emplace(words, params, assign);
  } else {
    ar& make_nvp("pact", pact_);
  }
  core::archive_named(ar, "classifier", classifier_, "provenance", provenance_);
  if (version >= 1) ar& make_nvp("working_resolution", resolution_.side);
  if constexpr (Archive::is_loading::value) resolution_.validate();
}

CENTRIST_INSTANTIATE_SERIALIZE(Model)

}  // namespace centrist::pipeline
