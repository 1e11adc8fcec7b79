#include "classifiers/pipeline/protocol.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "classifiers/pipeline/experiment_configs.hpp"
#include "classifiers/pipeline/selection.hpp"

namespace centrist::pipeline {
namespace {

TEST(Protocol, PaperSetsWhatThePaperStates) {
  for (const ExperimentConfig& c : with_protocol(standard_configs("all"), Protocol::paper)) {
    const TrainParams& p = c.params;
    EXPECT_EQ(c.protocol, Protocol::paper);
    EXPECT_FALSE(p.mirror_training) << c.name;
    EXPECT_TRUE(!p.resolution.automatic && p.resolution.fixed.native()) << c.name;
    EXPECT_FALSE(p.auto_C) << c.name;
    const classifiers::ClassifierParams cp = p.classifier_params(42);  // L = 0 length: gamma must stay 2^-7
    if (const auto* hik = std::get_if<classifiers::HikSvmParams>(&cp)) {
      EXPECT_EQ(hik->C, 1.0);
      EXPECT_EQ(hik->multiclass.strategy, classifiers::MulticlassStrategy::one_vs_one);
      EXPECT_EQ(p.codebook.sample.patch.normalization, codebook::PatchNormalization::l1);
      EXPECT_EQ(p.codebook.sample.patch.scale, 128);
      EXPECT_EQ(p.codebook.sample.patch.min_variance, 5.0f);
      EXPECT_EQ(p.bow.normalization, codebook::BowNormalization::none);  // libHIK: raw codeword counts
      EXPECT_EQ(p.bow.weighting, codebook::LevelWeighting::libhik);      // weighted 1, 2, 4
    } else if (const auto* svm = std::get_if<classifiers::KernelSvmParams>(&cp); svm && c.name == "pact-linear") {
      // LIBSVM's linear kernel, as the paper's C = 2^-5 was chosen with.
      EXPECT_EQ(svm->kernel.kind, kernels::KernelKind::linear);
      EXPECT_EQ(svm->C, 0x1p-5);
      EXPECT_FALSE(svm->probability);
      EXPECT_EQ(svm->scaling, classifiers::FeatureScaling::unit_range);
      EXPECT_EQ(svm->multiclass.strategy, classifiers::MulticlassStrategy::one_vs_one);
    } else if (svm) {
      EXPECT_EQ(svm->C, 8.0) << c.name;
      EXPECT_EQ(svm->kernel.kind, kernels::KernelKind::rbf) << c.name;
      EXPECT_EQ(svm->kernel.gamma, 0x1p-7) << c.name;
      EXPECT_TRUE(svm->probability) << c.name;
      EXPECT_EQ(svm->multiclass.strategy, classifiers::MulticlassStrategy::one_vs_one);
    } else {
      EXPECT_FALSE(std::holds_alternative<classifiers::LinearSvmParams>(cp)) << c.name;
      EXPECT_EQ(c.name, "pact-1nn");
      EXPECT_FALSE(p.pact.block_stats);
      const auto* nn = std::get_if<classifiers::NearestNeighborParams>(&cp);
      ASSERT_NE(nn, nullptr);
      EXPECT_EQ(nn->scaling, classifiers::FeatureScaling::none);  // raw vectors, where the default scales them
      EXPECT_EQ(nn->metric, classifiers::NeighborMetric::euclidean);
    }
  }
}

TEST(Protocol, DefaultChangesNothingAndNamesParse) {
  TrainParams p;
  p.encoder = EncoderKind::pact;
  TrainParams q = p;
  apply_protocol(Protocol::standard, q);
  EXPECT_EQ(q.mirror_training, p.mirror_training);
  EXPECT_TRUE(q.rbf_gamma_per_dimension);
  EXPECT_EQ(protocol_from_string("paper"), Protocol::paper);
  EXPECT_EQ(to_string(protocol_from_string("default")), "default");
  EXPECT_THROW(protocol_from_string("both"), std::invalid_argument);
}

TEST(Protocol, FifteenSceneIsRecognisedByItsClassNames) {
  std::vector<std::string> names = {"bedroom", "CALsuburb", "industrial", "kitchen", "livingroom",
                                    "MITcoast", "MITforest", "MIThighway", "MITinsidecity", "MITmountain",
                                    "MITopencountry", "MITstreet", "MITtallbuilding", "PARoffice", "store"};
  EXPECT_TRUE(is_scene15(names));
  std::reverse(names.begin(), names.end());
  EXPECT_TRUE(is_scene15(names));
  names[0] = "garage";
  EXPECT_FALSE(is_scene15(names));
  names[0] = "bedroom";  // a duplicate instead of "store"
  EXPECT_FALSE(is_scene15(names));
  EXPECT_FALSE(is_scene15({"class0", "class1"}));
}

TEST(Selection, AxesParseAndCandidatesVary) {
  const SelectionAxis a = parse_selection_axis("patch-norm=sqrt,l1");
  EXPECT_EQ(a.setting, "patch-norm");
  EXPECT_EQ(a.values, (std::vector<std::string>{"sqrt", "l1"}));
  EXPECT_THROW(parse_selection_axis("patch-norm=sqrt"), std::invalid_argument);
  EXPECT_THROW(parse_selection_axis("patch-norm=sqrt,cube"), std::invalid_argument);
  EXPECT_THROW(parse_selection_axis("colour=on,off"), std::invalid_argument);
  EXPECT_THROW(parse_selection_axis("kmeans-tolerance=1e-3,fast"), std::invalid_argument);
  // A bad value names the flag and the value, whichever parser rejects it.
  for (const char* bad : {"nn-metric=euclidean,cosine", "patch-norm=sqrt,cube"}) {
    try {
      parse_selection_axis(bad);
      ADD_FAILURE() << bad << ": no exception";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      const std::string text = bad;
      EXPECT_EQ(what.rfind("--select " + text.substr(0, text.find('=')) + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(text.substr(text.rfind(',') + 1)), std::string::npos) << what;
    }
  }
  const ExperimentConfig base = standard_configs("bow-euclidean").front();
  const auto c = selection_candidates(base, {a, parse_selection_axis("kmeans-tolerance=1e-3,5e-4")});
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].name, "bow-euclidean[patch-norm=sqrt kmeans-tolerance=1e-3]");
  EXPECT_EQ(c[3].candidate, "patch-norm=l1 kmeans-tolerance=5e-4");
  EXPECT_EQ(c[3].candidate_of, "bow-euclidean");
  EXPECT_EQ(c[3].params.codebook.sample.patch.normalization, codebook::PatchNormalization::l1);
  EXPECT_EQ(c[3].params.codebook.kmeans.tolerance, 5e-4);
  EXPECT_EQ(c[1].params.codebook.kmeans.tolerance, 5e-4);
}

TEST(Selection, NearestNeighbourSettingsSetTheOneNnOnly) {
  const ExperimentConfig nn = standard_configs("pact-1nn").front();
  const auto c = selection_candidates(nn, {parse_selection_axis("nn-scaling=none,unit-range"),
                                           parse_selection_axis("nn-metric=euclidean,hik")});
  ASSERT_EQ(c.size(), 4u);
  const auto params = [](const ExperimentConfig& e) { return std::get<classifiers::NearestNeighborParams>(e.params.classifier_params()); };
  EXPECT_EQ(params(c[0]).scaling, classifiers::FeatureScaling::none);
  EXPECT_EQ(params(c[1]).metric, classifiers::NeighborMetric::hik);
  EXPECT_EQ(params(c[3]).scaling, classifiers::FeatureScaling::unit_range);
  EXPECT_THROW(parse_selection_axis("nn-scaling=none,cubic"), std::invalid_argument);
  // Another classifier is left as it is.
  const ExperimentConfig rbf = standard_configs("pact-rbf").front();
  TrainParams p = rbf.params;
  apply_setting(p, "nn-scaling", "none");
  EXPECT_EQ(p.classifier_params(), rbf.params.classifier_params());
}

// The choice per split is the best cross-validated candidate (ties: the
// first), and the selection's test accuracy is that candidate's.
TEST(Selection, SummaryChoosesByCrossValidation) {
  ExperimentResult r;
  const double cv[2][3] = {{0.80, 0.70, 0.75}, {0.79, 0.71, 0.75}};
  const double test[2][3] = {{0.60, 0.90, 0.61}, {0.65, 0.50, 0.62}};
  for (int k = 0; k < 2; ++k) {
    ConfigResult c;
    c.config.name = "x[C=" + std::to_string(k) + "]";
    c.config.candidate_of = "x";
    c.config.candidate = "C=" + std::to_string(k);
    for (int s = 0; s < 3; ++s) {
      SplitResult sr;
      sr.selection_accuracy = cv[k][s];
      sr.mean_per_class_accuracy = test[k][s];
      c.splits.push_back(sr);
    }
    r.configs.push_back(c);
  }
  const std::vector<SelectionSummary> s = summarize_selection(r);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].chosen, (std::vector<std::size_t>{0, 1, 0}));  // split 2: a tie, the first
  EXPECT_NEAR(s[0].selected_test[1], 50.0, 1e-12);             // chosen by CV, although its test is lower
  EXPECT_NEAR(s[0].selected_mean, (60.0 + 50.0 + 61.0) / 3.0, 1e-12);
  EXPECT_EQ(s[0].candidates[1].chosen, 1);
  EXPECT_NEAR(s[0].candidates[1].test_vs_first.mean_difference, (5.0 - 40.0 + 1.0) / 3.0, 1e-12);
}

}  // namespace
}  // namespace centrist::pipeline
