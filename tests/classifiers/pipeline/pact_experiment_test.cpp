// The spatial PACT classifier settings of the paper (LIBSVM's one-vs-one
// C-SVC) and the indoor/outdoor protocol (14 scene classes trained, scored
// by group). Why: docs/pact-accuracy.md.
#include <numeric>
#include <string>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include "classifiers/pipeline/experiment.hpp"
#include "classifiers/pipeline/bow_features.hpp"
#include "classifiers/pipeline/feature_rows.hpp"
#include "classifiers/pipeline/pact_features.hpp"
#include "classifiers/pipeline/train_model.hpp"
#include "support/test_support.hpp"

namespace centrist::pipeline {
namespace {

using classifiers::MulticlassStrategy;

TEST(PactClassifier, DefaultIsTheOneVsOneRbfSvmOfThePaper) {
  const auto svm = std::get<classifiers::KernelSvmParams>(default_classifier(EncoderKind::pact));
  EXPECT_EQ(svm.kernel.kind, kernels::KernelKind::rbf);
  EXPECT_DOUBLE_EQ(svm.kernel.gamma, 0x1p-7);
  EXPECT_DOUBLE_EQ(svm.C, 8.0);
  EXPECT_EQ(svm.scaling, classifiers::FeatureScaling::unit_range);
  EXPECT_EQ(svm.multiclass.strategy, MulticlassStrategy::one_vs_one);
  EXPECT_TRUE(svm.probability);  // LIBSVM -b 1, as the paper
  // Bag of words keeps its HIK SVM.
  EXPECT_EQ(classifiers::kind_of(default_classifier(EncoderKind::bow)), classifiers::ClassifierKind::hik_svm);

  TrainParams p;
  p.encoder = EncoderKind::pact;
  const auto l0 = std::get<classifiers::KernelSvmParams>(p.classifier_params(42));
  EXPECT_DOUBLE_EQ(l0.kernel.gamma, 0x1p-7 * 31.0);
  EXPECT_EQ(l0.multiclass.strategy, MulticlassStrategy::one_vs_one);
}

TEST(PactExperimentConfigs, EverySvmIsOneVsOne) {
  for (const ExperimentConfig& c : standard_configs("pact")) {
    const classifiers::ClassifierParams cp = c.params.classifier_params(1302);
    SCOPED_TRACE(c.name);
    if (const auto* svm = std::get_if<classifiers::KernelSvmParams>(&cp)) {
      EXPECT_EQ(svm->multiclass.strategy, MulticlassStrategy::one_vs_one);
      EXPECT_DOUBLE_EQ(svm->C, 8.0);
    } else if (const auto* linear = std::get_if<classifiers::LinearSvmParams>(&cp)) {
      EXPECT_EQ(c.name, "pact-linear");
      EXPECT_EQ(linear->multiclass.strategy, MulticlassStrategy::one_vs_one);
      EXPECT_DOUBLE_EQ(linear->C, 0x1p-5);
    } else {
      EXPECT_EQ(c.name, "pact-1nn");
      EXPECT_FALSE(c.params.pact.block_stats);
      const auto* nn = std::get_if<classifiers::NearestNeighborParams>(&cp);
      ASSERT_NE(nn, nullptr);
      EXPECT_EQ(nn->scaling, classifiers::FeatureScaling::unit_range);
    }
  }
}

// 15 classes with the 15-scene names; indoor scenes are stripes (kinds 0, 1),
// outdoor scenes blobs, gradients or checkerboards (kinds 2..4), so scenes of
// one group are confusable with each other but not with the other group.
LoadedImages scene_named_images(int per_class) {
  const std::vector<std::string> names = {"CALsuburb",  "MITcoast",       "MITforest", "MIThighway",
                                          "MITinsidecity", "MITmountain", "MITopencountry", "MITstreet",
                                          "MITtallbuilding", "PARoffice", "bedroom",   "industrial",
                                          "kitchen",    "livingroom",     "store"};
  LoadedImages loaded;
  loaded.data.root = "synthetic";
  loaded.data.class_names = names;
  int outdoor = 0, indoor = 0;
  for (int c = 0; c < static_cast<int>(names.size()); ++c) {
    const int group = indoor_outdoor_label(names[static_cast<std::size_t>(c)]);
    const int kind = group == 0 ? (indoor++ % 2) : group == 1 ? 2 + (outdoor++ % 3) : 4;
    for (int i = 0; i < per_class; ++i) {
      loaded.data.images.push_back({"synthetic/" + names[static_cast<std::size_t>(c)] + "/" + std::to_string(i), c});
      loaded.gray.push_back(testing::synthetic_scene(kind, 64, 72, static_cast<std::uint64_t>(100 * c + i)));
    }
  }
  loaded.usable.assign(loaded.data.images.size(), true);
  loaded.packed_index.assign(loaded.data.images.size(), 0);
  return loaded;
}

TEST(IndoorOutdoor, TrainsOnTheFourteenScenesAndScoresTheirGroups) {
  const LoadedImages images = scene_named_images(10);
  ExperimentParams ep;
  ep.splits = 1;
  ep.train_per_class = 6;
  const ExperimentResult r = run_experiment(images, standard_configs("indoor-outdoor"), ep);
  ASSERT_EQ(r.configs.size(), 1u);
  const ConfigResult& c = r.configs[0];
  EXPECT_EQ(c.class_names, (std::vector<std::string>{"indoor", "outdoor"}));
  ASSERT_EQ(c.splits.size(), 1u);
  const classifiers::ConfusionMatrix& m = c.splits[0].confusion;
  ASSERT_EQ(m.num_classes(), 2);
  // Test images: 4 per class, industrial left out; 5 indoor and 9 outdoor scenes.
  EXPECT_EQ(m.count(0, 0) + m.count(0, 1), 5 * 4);
  EXPECT_EQ(m.count(1, 0) + m.count(1, 1), 9 * 4);
  EXPECT_GT(c.mean(), 0.9);
  EXPECT_GT(c.mean_overall(), 0.9);
}

}  // namespace
}  // namespace centrist::pipeline
