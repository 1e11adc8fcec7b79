// One generic round trip for every archived classifier type (OpenCV's
// test_save_load.cpp, FLANN's TestSave): save, load, save again -> the same
// bytes; scores bit-identical before and after; untrained objects refuse to
// be saved; damaged content is a ModelFileError.
#include <stdexcept>
#include <string>
#include <type_traits>

#include <gtest/gtest.h>

#include "classifier_test_data.hpp"
#include "classifiers/any_classifier.hpp"
#include "core/model_file.hpp"
#include "support/test_support.hpp"

namespace centrist::classifiers {
namespace {

using core::ArchiveFormat;

constexpr ArchiveFormat kFormats[] = {ArchiveFormat::binary, ArchiveFormat::text, ArchiveFormat::xml};

struct Data {
  SyntheticData bow_train, bow_test, blob_train, blob_test;
  Data() {
    test::small_bow(bow_train, bow_test);
    test::small_blobs(blob_train, blob_test);
  }
};

template <class T>
void expect_round_trip(const T& trained, const RowMatrixXf& test_X, const std::string& what) {
  const RowMatrixXf before = trained.score_all(test_X);
  for (ArchiveFormat f : kFormats) {
    const std::string bytes = core::serialize_to_string(trained, f);
    const T loaded = core::deserialize_from_string<T>(bytes, f);
    EXPECT_EQ(core::serialize_to_string(loaded, f), bytes) << what << " in " << core::to_string(f);
    EXPECT_EQ(loaded.score_all(test_X), before) << what << " in " << core::to_string(f);
    EXPECT_EQ(loaded.num_classes(), trained.num_classes());
    EXPECT_EQ(loaded.dimension(), trained.dimension());
  }
}

TEST(ClassifierSerialization, EveryClassifierRoundTripsToIdenticalBytesAndScores) {
  const Data d;
  HikSvm hik = train_hik_svm(d.bow_train.X, d.bow_train.labels, 5);
  expect_round_trip(hik, d.bow_test.X, "HikSvm exact");
  hik.set_evaluation(HikEvaluation::table, 16);
  expect_round_trip(hik, d.bow_test.X, "HikSvm table");
  HikSvmParams ovo;
  ovo.multiclass.strategy = MulticlassStrategy::one_vs_one;
  ovo.multiclass.class_weights = {1, 2, 1, 1, 0.5};
  expect_round_trip(train_hik_svm(d.bow_train.X, d.bow_train.labels, 5, ovo), d.bow_test.X, "HikSvm one-vs-one");

  KernelSvm rbf;
  rbf.train(d.blob_train.X, d.blob_train.labels, 4);
  expect_round_trip(rbf, d.blob_test.X, "KernelSvm rbf");
  KernelSvmParams lin;
  lin.kernel = {kernels::KernelKind::linear, 1.0};
  lin.scaling = FeatureScaling::none;  // no scaler in the archive
  lin.multiclass.strategy = MulticlassStrategy::one_vs_one;
  KernelSvm linear_kernel(lin);
  linear_kernel.train(d.blob_train.X, d.blob_train.labels, 4);
  expect_round_trip(linear_kernel, d.blob_test.X, "KernelSvm linear, one-vs-one, unscaled");
  KernelSvmParams prob;
  prob.multiclass.strategy = MulticlassStrategy::one_vs_one;
  prob.probability = true;
  KernelSvm probability(prob);
  probability.train(d.blob_train.X, d.blob_train.labels, 4);
  expect_round_trip(probability, d.blob_test.X, "KernelSvm rbf, one-vs-one, probability output");

  LinearSvm linear;
  linear.train(d.blob_train.X, d.blob_train.labels, 4);
  expect_round_trip(linear, d.blob_test.X, "LinearSvm");

  HikLinearSvm hik_linear;
  hik_linear.train(d.bow_train.X, d.bow_train.labels, 5);
  expect_round_trip(hik_linear, d.bow_test.X, "HikLinearSvm homogeneous");
  HikLinearSvmParams pw;
  pw.map.kind = HikMapKind::piecewise;
  pw.multiclass.strategy = MulticlassStrategy::one_vs_one;
  HikLinearSvm piecewise(pw);
  piecewise.train(d.bow_train.X, d.bow_train.labels, 5);
  expect_round_trip(piecewise, d.bow_test.X, "HikLinearSvm piecewise, one-vs-one");

  for (NeighborMetric m : {NeighborMetric::euclidean, NeighborMetric::hik}) {
    NearestNeighbor nn(NearestNeighborParams{m, FeatureScaling::unit_range});
    nn.train(d.blob_train.X, d.blob_train.labels, 4);
    expect_round_trip(nn, d.blob_test.X, "NearestNeighbor " + to_string(m));
  }

  const FeatureScaler scaler = FeatureScaler::fit(d.blob_train.X);
  for (ArchiveFormat f : kFormats) {
    const std::string bytes = core::serialize_to_string(scaler, f);
    const auto back = core::deserialize_from_string<FeatureScaler>(bytes, f);
    EXPECT_EQ(back, scaler);
    EXPECT_EQ(back.transform(d.blob_test.X), scaler.transform(d.blob_test.X));
    EXPECT_EQ(core::serialize_to_string(back, f), bytes);
  }
}

TEST(ClassifierSerialization, AnyClassifierRoundTripsEveryKindThroughModelFiles) {
  const Data d;
  testing::ScratchDir dir("classifier-files");
  for (ClassifierKind kind : {ClassifierKind::hik_svm, ClassifierKind::kernel_svm, ClassifierKind::linear_svm,
                              ClassifierKind::nearest_neighbor, ClassifierKind::hik_linear}) {
    const bool bow = kind == ClassifierKind::hik_svm || kind == ClassifierKind::hik_linear;
    const SyntheticData& train = bow ? d.bow_train : d.blob_train;
    const SyntheticData& test = bow ? d.bow_test : d.blob_test;
    const AnyClassifier c = AnyClassifier::train(default_params(kind), train.X, train.labels, bow ? 5 : 4);
    EXPECT_EQ(c.kind(), kind);
    const RowMatrixXf before = c.get().score_all(test.X);
    for (ArchiveFormat f : kFormats) {
      const auto file = dir / (to_string(kind) + "-" + core::to_string(f));
      core::save_object(file, to_string(kind), c, f);
      const auto loaded = core::load_object<AnyClassifier>(file, to_string(kind));
      EXPECT_EQ(loaded.kind(), kind);
      EXPECT_EQ(loaded.get().score_all(test.X), before) << to_string(kind);
      EXPECT_EQ(core::serialize_to_string(loaded, f), core::serialize_to_string(c, f));
    }
  }
}

TEST(ClassifierSerialization, SavingAnUntrainedClassifierThrows) {
  EXPECT_THROW(core::serialize_to_string(HikSvm{}), std::logic_error);
  EXPECT_THROW(core::serialize_to_string(KernelSvm{}), std::logic_error);
  EXPECT_THROW(core::serialize_to_string(LinearSvm{}), std::logic_error);
  EXPECT_THROW(core::serialize_to_string(HikLinearSvm{}), std::logic_error);
  EXPECT_THROW(core::serialize_to_string(NearestNeighbor{}), std::logic_error);
  EXPECT_THROW(core::serialize_to_string(AnyClassifier{}), std::logic_error);
  EXPECT_THROW(core::serialize_to_string(AnyClassifier(default_params(ClassifierKind::hik_svm))), std::logic_error);
  EXPECT_THROW(core::serialize_to_string(FeatureScaler{}), std::logic_error);
  testing::ScratchDir dir("classifier-untrained");
  EXPECT_THROW(core::save_object(dir / "x", "hik-svm", AnyClassifier{}), std::logic_error);
  EXPECT_FALSE(std::filesystem::exists(dir / "x"));
}

// What ConcreteClassifier gives every classifier: its kind, parameters
// checked when it is made, and an error that names the class when an
// untrained one is saved.
template <class C>
void expect_concrete_classifier(ClassifierKind kind, const char* name, const typename std::decay_t<decltype(C{}.params())>& bad) {
  EXPECT_EQ(C{}.kind(), kind) << name;
  EXPECT_THROW(C{bad}, std::invalid_argument) << name;
  try {
    (void)core::serialize_to_string(C{});
    ADD_FAILURE() << name << ": saving an untrained classifier did not throw";
  } catch (const std::logic_error& e) {
    EXPECT_EQ(std::string(e.what()), std::string("saving ") + name + ": the " + to_string(kind) + " classifier is not trained");
  }
}

TEST(ClassifierSerialization, EveryClassifierChecksItsParametersAndNamesItselfWhenUntrained) {
  HikSvmParams hik;
  hik.C = -1.0;
  expect_concrete_classifier<HikSvm>(ClassifierKind::hik_svm, "HikSvm", hik);
  KernelSvmParams kernel;
  kernel.cache_mb = 0.0;
  expect_concrete_classifier<KernelSvm>(ClassifierKind::kernel_svm, "KernelSvm", kernel);
  LinearSvmParams linear;
  linear.max_epochs = 0;
  expect_concrete_classifier<LinearSvm>(ClassifierKind::linear_svm, "LinearSvm", linear);
  HikLinearSvmParams hik_linear;
  hik_linear.tolerance = 0.0;
  expect_concrete_classifier<HikLinearSvm>(ClassifierKind::hik_linear, "HikLinearSvm", hik_linear);
  // NearestNeighborParams has no invalid value: its validate() accepts every metric and scaling.
  EXPECT_EQ(NearestNeighbor{}.kind(), ClassifierKind::nearest_neighbor);
  EXPECT_NO_THROW(NearestNeighbor{NearestNeighborParams{}});
}

TEST(ClassifierSerialization, InconsistentContentIsAModelFileError) {
  const Data d;
  const AnyClassifier c = AnyClassifier::train(default_params(ClassifierKind::hik_svm), d.bow_train.X,
                                               d.bow_train.labels, 5);
  testing::ScratchDir dir("classifier-damaged");
  const std::string xml = core::serialize_to_string(c, ArchiveFormat::xml);
  const auto write = [&](const std::string& name, std::string payload) {
    const auto file = dir / name;
    core::write_model_file(file, core::pack_model_file("hik-svm", ArchiveFormat::xml, payload));
    return file;
  };
  // An unknown kind name.
  std::string bad_kind = xml;
  bad_kind.replace(bad_kind.find("<kind>hik-svm</kind>"), 20, "<kind>hik-svx</kind>");
  EXPECT_THROW(core::load_object<AnyClassifier>(write("kind", bad_kind), "hik-svm"), ModelFileError);
  // A class count that does not match the stored binary tasks.
  std::string bad_classes = xml;
  bad_classes.replace(bad_classes.find("<num_classes>5</num_classes>"), 28, "<num_classes>6</num_classes>");
  EXPECT_THROW(core::load_object<AnyClassifier>(write("classes", bad_classes), "hik-svm"), ModelFileError);
  // An unknown enum name inside the parameters.
  std::string bad_enum = xml;
  bad_enum.replace(bad_enum.find("one-vs-rest"), 11, "one-vs-all!");
  EXPECT_THROW(core::load_object<AnyClassifier>(write("enum", bad_enum), "hik-svm"), ModelFileError);
}

TEST(ClassifierSerialization, InconsistentHikLinearContentIsAModelFileError) {
  const Data d;
  HikLinearSvmParams p;
  p.map.kind = HikMapKind::piecewise;
  const AnyClassifier c = AnyClassifier::train(p, d.bow_train.X, d.bow_train.labels, 5);
  testing::ScratchDir dir("hik-linear-damaged");
  const std::string xml = core::serialize_to_string(c, ArchiveFormat::xml);
  const auto load = [&](const std::string& name, const std::string& payload) {
    const auto file = dir / name;
    core::write_model_file(file, core::pack_model_file("hik-linear", ArchiveFormat::xml, payload));
    return core::load_object<AnyClassifier>(file, "hik-linear");
  };
  EXPECT_EQ(load("good", xml).get().score_all(d.bow_test.X), c.get().score_all(d.bow_test.X));
  // A homogeneous map with the piecewise map's weights: the wrong shape.
  std::string other_map = xml;
  other_map.replace(other_map.find("<kind>piecewise</kind>"), 22, "<kind>homogeneous</kind>");
  EXPECT_THROW(load("map", other_map), ModelFileError);
  // Another bin count: the weights no longer fit.
  std::string bins = xml;
  bins.replace(bins.find("<bins>16</bins>"), 15, "<bins>17</bins>");
  EXPECT_THROW(load("bins", bins), ModelFileError);
}

}  // namespace
}  // namespace centrist::classifiers
