// The memory-based classifier choice inside the training pipeline: with
// TrainParams::auto_classifier a Gram matrix beyond the memory limit gives
// the linear-time classifier; without it, an exact kernel SVM beyond the
// limit is a ResourceError that says what to use instead. The training set
// counts the mirror images.
#include <string>

#include <gtest/gtest.h>

#include "classifiers/pipeline/experiment_configs.hpp"
#include "classifiers/pipeline/loaded_images.hpp"
#include "classifiers/pipeline/train_model.hpp"
#include "core/errors.hpp"
#include "support/test_support.hpp"

namespace centrist::pipeline {
namespace {

class ClassifierChoicePipeline : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("pipeline-choice");
    testing::write_synthetic_dataset(*dir_ / "data", 3, 6);
    const core::Dataset data = core::scan_dataset(*dir_ / "data");
    LoadOptions o;
    o.gray = true;
    o.image.min_side = core::pact_min_image_side(2);
    images_ = new LoadedImages(load_images(data, o, core::DenseParams{}));
    for (std::size_t i = 0; i < data.images.size(); ++i) all_.push_back(i);
  }
  static void TearDownTestSuite() {
    delete images_;
    delete dir_;
  }
  static TrainParams params(EncoderKind encoder, bool automatic, std::uint64_t limit) {
    TrainParams p;
    p.encoder = encoder;
    p.codebook.kmeans.k = 8;
    p.auto_classifier = automatic;
    p.memory_limit_bytes = limit;
    return p;
  }
  static testing::ScratchDir* dir_;
  static LoadedImages* images_;
  static std::vector<std::size_t> all_;
};
testing::ScratchDir* ClassifierChoicePipeline::dir_ = nullptr;
LoadedImages* ClassifierChoicePipeline::images_ = nullptr;
std::vector<std::size_t> ClassifierChoicePipeline::all_;

// 18 images and their 18 mirror images: a 36 x 36 float Gram matrix, 5184 bytes.
TEST_F(ClassifierChoicePipeline, AutoChoosesByTheGramMatrixOfTheTrainingSet) {
  Model m = train_model(*images_, all_, params(EncoderKind::bow, true, 5184), {});
  EXPECT_EQ(m.classifier().kind(), classifiers::ClassifierKind::hik_svm);
  m = train_model(*images_, all_, params(EncoderKind::bow, true, 5183), {});
  EXPECT_EQ(m.classifier().kind(), classifiers::ClassifierKind::hik_linear);
  m = train_model(*images_, all_, params(EncoderKind::pact, true, 5183), {});
  EXPECT_EQ(m.classifier().kind(), classifiers::ClassifierKind::linear_svm);
  TrainParams unmirrored = params(EncoderKind::bow, true, 1296);  // 18 x 18 floats
  unmirrored.mirror_training = false;
  EXPECT_EQ(train_model(*images_, all_, unmirrored, {}).classifier().kind(), classifiers::ClassifierKind::hik_svm);
}

TEST_F(ClassifierChoicePipeline, AnExactSvmBeyondTheLimitSaysWhatToUse) {
  try {
    train_model(*images_, all_, params(EncoderKind::bow, false, 5183), {});
    FAIL() << "trained beyond the memory limit";
  } catch (const ResourceError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("Gram matrix of 36 training samples"), std::string::npos) << m;
    EXPECT_NE(m.find("--classifier hik-linear"), std::string::npos) << m;
  }
  // Classifiers without a Gram matrix ignore the limit.
  TrainParams linear = params(EncoderKind::bow, false, 1);
  linear.classifier = classifiers::HikLinearSvmParams{};
  EXPECT_EQ(train_model(*images_, all_, linear, {}).classifier().kind(), classifiers::ClassifierKind::hik_linear);
}

// The hik-linear configurations are asked for by name; bow / all stay the paper's table.
TEST(ExperimentConfigs, HikLinearConfigurationsAreNamedOnly) {
  for (const char* set : {"bow", "all"}) {
    for (const ExperimentConfig& c : standard_configs(set)) {
      EXPECT_EQ(c.name.find("linear") == std::string::npos || c.name == "pact-linear", true) << set << ": " << c.name;
    }
  }
  const std::vector<ExperimentConfig> named = standard_configs("bow-euclidean-linear,bow-hik-linear");
  ASSERT_EQ(named.size(), 2u);
  for (const ExperimentConfig& c : named) {
    EXPECT_EQ(classifiers::kind_of(c.params.classifier_params()), classifiers::ClassifierKind::hik_linear);
  }
  EXPECT_EQ(named[0].params.codebook.kmeans.kernel, codebook::CodebookKernel::euclidean);
  EXPECT_EQ(named[1].params.codebook.kmeans.kernel, codebook::CodebookKernel::hik);
}

}  // namespace
}  // namespace centrist::pipeline
