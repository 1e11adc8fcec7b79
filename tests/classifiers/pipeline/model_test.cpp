// centrist::Model: training through the pipeline, saving and loading in
// every archive format (bit-identical scores), rejection of damaged files,
// and the input checks of predict.
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/core.hpp>

#include "classifiers/pipeline/model.hpp"
#include "classifiers/pipeline/bow_features.hpp"
#include "classifiers/pipeline/feature_rows.hpp"
#include "classifiers/pipeline/pact_features.hpp"
#include "classifiers/pipeline/train_model.hpp"
#include "core/dataset.hpp"
#include "core/errors.hpp"
#include "core/image.hpp"
#include "core/model_file.hpp"
#include "support/test_support.hpp"

namespace centrist::pipeline {
namespace {
namespace fs = std::filesystem;

constexpr int kClasses = 4;
constexpr int kPerClass = 12;

// One configuration of the encoder and classifier.
struct ModelConfig {
  const char* name;
  EncoderKind encoder;
  classifiers::ClassifierKind classifier;
};

const ModelConfig kConfigs[] = {
    {"bow_hik", EncoderKind::bow, classifiers::ClassifierKind::hik_svm},
    {"pact_rbf", EncoderKind::pact, classifiers::ClassifierKind::kernel_svm},
    {"pact_1nn", EncoderKind::pact, classifiers::ClassifierKind::nearest_neighbor},
    {"pact_linear", EncoderKind::pact, classifiers::ClassifierKind::linear_svm},
};

TrainParams params_for(const ModelConfig& c) {
  TrainParams p;
  p.encoder = c.encoder;
  p.codebook.kmeans.k = 16;
  p.classifier = classifiers::default_params(c.classifier);
  if (c.classifier == classifiers::ClassifierKind::nearest_neighbor) p.pact.block_stats = false;
  p.seed = 3;
  // The round trips do not depend on how the classifier was trained; without
  // the mirror images the models are half the size (and the suite, under
  // the sanitizers, half as long). Mirror training: pipeline_test.cpp.
  p.mirror_training = false;
  return p;
}

// The dataset, its loaded images and one trained model per configuration,
// made once for the whole suite.
struct Fixture {
  testing::ScratchDir dir{"model-test"};
  core::Dataset data;
  LoadedImages loaded;
  std::vector<cv::Mat> probe_images;  // a few images of every class
  std::vector<Model> models;

  Fixture() {
    testing::write_synthetic_dataset(dir / "data", kClasses, kPerClass, 96, 112, 11);
    data = core::scan_dataset(dir / "data");
    LoadOptions options;
    options.descriptors = true;
    options.gray = true;
    options.image.min_side = core::pact_min_image_side(2);
    std::vector<fs::path> files;
    for (const core::LabeledImage& image : data.images) files.push_back(image.path);
    options.image.resolution = core::median_resolution(files);  // what training chooses by default
    loaded = load_images(data, options, core::DenseParams{});
    std::vector<std::size_t> all;
    for (std::size_t i = 0; i < data.images.size(); ++i) all.push_back(i);
    for (const ModelConfig& c : kConfigs) {
      ModelProvenance provenance;
      provenance.data_path = data.root.string();
      models.push_back(train_model(loaded, all, params_for(c), provenance));
    }
    for (int c = 0; c < kClasses; ++c)
      for (int i = 0; i < 3; ++i) probe_images.push_back(testing::synthetic_scene(c, 96, 112, 900 + c * 10 + i));
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

bool bit_identical(const Prediction& a, const Prediction& b) {
  return a.label == b.label && a.class_name == b.class_name &&
         std::memcmp(&a.score, &b.score, sizeof(float)) == 0 && a.scores.size() == b.scores.size() &&
         std::memcmp(a.scores.data(), b.scores.data(), a.scores.size() * sizeof(float)) == 0;
}

void write_bytes(const fs::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

class ModelRoundTrip : public ::testing::TestWithParam<int> {
 protected:
  const ModelConfig& config() const { return kConfigs[GetParam()]; }
  const Model& model() const { return fixture().models[static_cast<std::size_t>(GetParam())]; }
  fs::path file(const std::string& suffix) const { return fixture().dir / (std::string(config().name) + suffix); }
};

TEST_P(ModelRoundTrip, TrainedModelDescribesItself) {
  const Model& m = model();
  EXPECT_FALSE(m.empty());
  EXPECT_EQ(m.encoder(), config().encoder);
  EXPECT_EQ(m.classifier().kind(), config().classifier);
  ASSERT_EQ(m.num_classes(), kClasses);
  EXPECT_EQ(m.class_names(), fixture().data.class_names);
  EXPECT_EQ(m.bow() != nullptr, config().encoder == EncoderKind::bow);
  EXPECT_EQ(m.pact() != nullptr, config().encoder == EncoderKind::pact);
  if (m.bow()) {
    EXPECT_EQ(m.bow()->words(), 16);
  }
  EXPECT_EQ(m.provenance().training_images, static_cast<std::uint64_t>(kClasses * kPerClass));
  EXPECT_EQ(m.provenance().skipped_images, 0u);
  EXPECT_EQ(m.provenance().seed, 3u);
  EXPECT_EQ(m.provenance().library_version, core::library_version());
  EXPECT_FALSE(m.provenance().created.empty());
  EXPECT_GT(m.provenance().training_accuracy, 0.5);
  EXPECT_EQ(m.features(fixture().probe_images[0]).size(), m.feature_dimension());
}

TEST_P(ModelRoundTrip, SaveLoadSaveGivesIdenticalBytesAndScores) {
  const Model& m = model();
  m.save(file(".cnt"));
  const Model loaded = Model::load(file(".cnt"));
  loaded.save(file("-again.cnt"));
  const std::string first = core::read_whole_file(file(".cnt"));
  EXPECT_GT(first.size(), core::kHeaderSize);
  EXPECT_EQ(first, core::read_whole_file(file("-again.cnt")));
  EXPECT_EQ(loaded.class_names(), m.class_names());
  EXPECT_EQ(loaded.provenance(), m.provenance());
  EXPECT_EQ(loaded.feature_dimension(), m.feature_dimension());
  EXPECT_EQ(loaded.min_image_side(), m.min_image_side());
  for (const cv::Mat& image : fixture().probe_images) {
    EXPECT_TRUE(bit_identical(m.predict(image), loaded.predict(image)));
  }
}

TEST_P(ModelRoundTrip, BytesInMemoryAreTheFileBytes) {
  const Model& m = model();
  m.save(file("-bytes.cnt"));
  const std::string bytes = m.to_bytes();
  EXPECT_EQ(bytes, core::read_whole_file(file("-bytes.cnt")));
  const Model back = Model::from_bytes(bytes, "in-memory");
  for (const cv::Mat& image : fixture().probe_images) EXPECT_EQ(back.predict(image).scores, m.predict(image).scores);
  EXPECT_THROW((void)Model().to_bytes(), std::logic_error);
}

TEST_P(ModelRoundTrip, TextAndXmlArchivesRoundTripExactly) {
  const Model& m = model();
  m.save(file("-ref.cnt"));
  const std::string reference = core::read_whole_file(file("-ref.cnt"));
  for (auto archive : {core::ArchiveFormat::text, core::ArchiveFormat::xml}) {
    const fs::path f = file("-" + core::to_string(archive) + ".cnt");
    m.save(f, archive);
    EXPECT_EQ(core::read_model_header(f).archive, archive);
    const Model loaded = Model::load(f);
    // Back in binary it is the same file: every float survived the text.
    loaded.save(file("-rebinary.cnt"));
    EXPECT_EQ(core::read_whole_file(file("-rebinary.cnt")), reference) << core::to_string(archive);
    for (const cv::Mat& image : fixture().probe_images) {
      EXPECT_TRUE(bit_identical(m.predict(image), loaded.predict(image))) << core::to_string(archive);
    }
  }
}

TEST_P(ModelRoundTrip, PredictManyEqualsPredictEach) {
  const Model& m = model();
  const std::vector<Prediction> many = m.predict(fixture().probe_images);
  ASSERT_EQ(many.size(), fixture().probe_images.size());
  int correct = 0;
  for (std::size_t i = 0; i < many.size(); ++i) {
    const Prediction one = m.predict(fixture().probe_images[i]);
    EXPECT_TRUE(bit_identical(many[i], one)) << i;
    ASSERT_EQ(one.scores.size(), static_cast<std::size_t>(kClasses));
    EXPECT_EQ(one.score, one.scores[static_cast<std::size_t>(one.label)]);
    for (float s : one.scores) EXPECT_LE(s, one.score);
    EXPECT_EQ(one.class_name, m.class_names()[static_cast<std::size_t>(one.label)]);
    const std::vector<float> f = m.features(fixture().probe_images[i]);
    EXPECT_TRUE(bit_identical(m.predict_features(f.data()), one)) << i;
    correct += one.label == static_cast<int>(i) / 3 ? 1 : 0;
  }
  // Fresh images of the synthetic classes are mostly recognised.
  EXPECT_GE(correct, static_cast<int>(many.size()) * 2 / 3);
  EXPECT_TRUE(m.predict(std::vector<cv::Mat>{}).empty());
}

TEST_P(ModelRoundTrip, EveryBitFlipIsRejected) {
  const Model& m = model();
  m.save(file("-flip.cnt"));
  const std::string good = core::read_whole_file(file("-flip.cnt"));
  const fs::path damaged = file("-flipped.cnt");
  const std::size_t flips = 200;
  for (std::size_t k = 0; k < flips; ++k) {
    // Every header byte, then positions spread over the payload.
    const std::size_t pos = k < core::kHeaderSize ? k : core::kHeaderSize + (k - core::kHeaderSize) * (good.size() - core::kHeaderSize) / (flips - core::kHeaderSize);
    std::string bad = good;
    bad[pos] = static_cast<char>(bad[pos] ^ (1 << (k % 8)));
    write_bytes(damaged, bad);
    EXPECT_THROW(Model::load(damaged), ModelFileError) << "bit " << k % 8 << " of byte " << pos;
  }
}

INSTANTIATE_TEST_SUITE_P(Configs, ModelRoundTrip, ::testing::Range(0, static_cast<int>(std::size(kConfigs))),
                         [](const ::testing::TestParamInfo<int>& info) { return std::string(kConfigs[info.param].name); });

TEST(ModelFile, EveryTruncationIsRejected) {
  const Model& m = fixture().models[0];  // bag of words: the smallest file
  const fs::path file = fixture().dir / "truncate.cnt";
  m.save(file);
  const std::string good = core::read_whole_file(file);
  std::vector<std::size_t> lengths;
  for (std::size_t n = 0; n <= 80; ++n) lengths.push_back(n);
  for (std::size_t k = 0; k < 120; ++k) lengths.push_back(81 + k * (good.size() - 82) / 119);
  const fs::path cut = fixture().dir / "truncated.cnt";
  for (std::size_t n : lengths) {
    ASSERT_LT(n, good.size());
    write_bytes(cut, good.substr(0, n));
    try {
      (void)Model::load(cut);
      ADD_FAILURE() << "a " << n << "-byte prefix of " << good.size() << " bytes loaded";
    } catch (const ModelFileError& e) {
      EXPECT_NE(std::string(e.what()).find("truncated.cnt"), std::string::npos) << e.what();
    }
  }
  // Extra bytes at the end are damage too.
  write_bytes(cut, good + "x");
  EXPECT_THROW(Model::load(cut), ModelFileError);
}

TEST(ModelFile, MissingFileIsAModelFileError) {
  EXPECT_THROW(Model::load(fixture().dir / "no-such-model.cnt"), ModelFileError);
}

TEST(ModelFile, CodebookOrPactFileIsRejectedNamingItsKind) {
  const Model& bow = fixture().models[0];
  const Model& pact = fixture().models[1];
  const fs::path words = fixture().dir / "words.cnt";
  const fs::path basis = fixture().dir / "basis.cnt";
  bow.bow()->codebook().save(words);
  pact.pact()->save(basis);
  for (const auto& [file, kind] : {std::pair{words, "codebook"}, std::pair{basis, "pact"}}) {
    try {
      (void)Model::load(file);
      ADD_FAILURE() << kind << " file loaded as a model";
    } catch (const ModelFileError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(kind), std::string::npos) << what;
      EXPECT_NE(what.find("model"), std::string::npos) << what;
    }
  }
}

TEST(ModelFile, InconsistentPartsAreRejected) {
  const Model& bow = fixture().models[0];
  // Class names that do not match the classifier.
  EXPECT_THROW(Model::bag_of_words(*bow.bow(), bow.classifier(), {"a", "b"}, {}), std::invalid_argument);
  // A classifier trained on PACT features with a bag-of-words encoder.
  EXPECT_THROW(Model::bag_of_words(*bow.bow(), fixture().models[1].classifier(), bow.class_names(), {}),
               std::invalid_argument);
  EXPECT_THROW(Model::spatial_pact(core::SpatialPact(), fixture().models[1].classifier(), bow.class_names(), {}),
               std::invalid_argument);
  EXPECT_THROW(Model::bag_of_words(*bow.bow(), classifiers::AnyClassifier(), bow.class_names(), {}),
               std::invalid_argument);
}

TEST(ModelFile, EmptyModelCannotBeSavedOrUsed) {
  const Model empty;
  EXPECT_TRUE(empty.empty());
  const fs::path file = fixture().dir / "empty.cnt";
  EXPECT_THROW(empty.save(file), std::logic_error);
  EXPECT_FALSE(fs::exists(file));
  EXPECT_THROW((void)empty.predict(fixture().probe_images[0]), std::logic_error);
}

TEST(ModelPredict, TooSmallOrEmptyImageIsAnInputError) {
  for (const Model& m : fixture().models) {
    const int side = m.min_image_side();
    EXPECT_THROW((void)m.predict(testing::random_image(side - 1, 200, 1)), InputError);
    EXPECT_THROW((void)m.predict(testing::random_image(200, side - 1, 1)), InputError);
    EXPECT_NO_THROW((void)m.predict(testing::random_image(side, side, 1)));
    EXPECT_THROW((void)m.predict(cv::Mat()), InputError);
    EXPECT_THROW((void)m.predict(cv::Mat(40, 40, CV_64F, cv::Scalar(0))), InputError);
  }
}

TEST(ModelPredict, ColourAndSixteenBitImagesGiveTheGrayPrediction) {
  const cv::Mat1b gray = testing::synthetic_scene(2, 96, 112, 4242);
  cv::Mat colour;
  cv::merge(std::vector<cv::Mat>{gray, gray, gray}, colour);
  cv::Mat alpha;
  cv::merge(std::vector<cv::Mat>{gray, gray, gray, cv::Mat1b(gray.size(), 255)}, alpha);
  cv::Mat deep;
  gray.convertTo(deep, CV_16U, 257.0);
  for (const Model& m : fixture().models) {
    const Prediction reference = m.predict(gray);
    EXPECT_TRUE(bit_identical(m.predict(colour), reference));
    EXPECT_TRUE(bit_identical(m.predict(alpha), reference));
    EXPECT_TRUE(bit_identical(m.predict(deep), reference));
  }
}

// A photo at a multiple of the training images' size is brought back to
// their scale before it is described: a pixel-replicated 2x, 3x or 8x copy
// shrinks (area interpolation) to exactly the original pixels, so every
// model gives the same scores to the copy as to the original.
TEST(ModelPredict, EnlargedCopiesGiveTheOriginalsPrediction) {
  for (const Model& m : fixture().models) {
    ASSERT_FALSE(m.resolution().native());
    for (const cv::Mat& probe : fixture().probe_images) {
      const Prediction reference = m.predict(probe);
      for (const int factor : {2, 3, 8}) {
        cv::Mat big;
        cv::resize(probe, big, cv::Size(), factor, factor, cv::INTER_NEAREST);
        EXPECT_TRUE(bit_identical(m.predict(big), reference)) << "factor " << factor;
      }
    }
  }
}

// A model file written before the working resolution (format version 0)
// still loads, describes images at their native size, and gives the
// decision values it gave when it was written.
TEST(ModelFile, VersionZeroFilesPredictAsTheyDid) {
  const fs::path dir = testing::test_data_dir() / "model-v0";
  const Model m = Model::load(dir / "bow.cmodel");
  EXPECT_TRUE(m.resolution().native());
  testing::ScratchDir scratch("model-v0");
  testing::write_synthetic_dataset(scratch / "data", 3, 6, 96, 112, 21);
  std::ifstream expected(dir / "bow-predictions.txt");
  std::string line;
  int checked = 0;
  while (std::getline(expected, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string file, class_name;
    double score = 0;
    ASSERT_TRUE(fields >> file >> class_name >> score) << line;
    const Prediction p = m.predict_file(scratch / "data" / file);
    EXPECT_EQ(p.class_name, class_name) << file;
    EXPECT_EQ(p.score, static_cast<float>(score)) << file;
    ++checked;
  }
  EXPECT_EQ(checked, 18);
}

TEST(ModelEnums, EncoderNamesRoundTrip) {
  for (EncoderKind k : {EncoderKind::bow, EncoderKind::pact}) EXPECT_EQ(encoder_kind_from_string(to_string(k)), k);
  EXPECT_THROW(encoder_kind_from_string("sift"), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::pipeline
