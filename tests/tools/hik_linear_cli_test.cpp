// `centrist train --classifier hik-linear` and `--classifier auto` end to
// end on generated images: the model file holds the chosen classifier,
// predicts, and reports it; bad combinations are clear errors.
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "classifiers/pipeline/model.hpp"
#include "support/test_support.hpp"

namespace centrist {
namespace {
namespace fs = std::filesystem;
using testing::quote;
using testing::run_command;

std::string centrist_cmd(std::initializer_list<std::string> args) { return testing::centrist_command("", args); }

class HikLinearCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("cli-hik-linear");
    testing::write_synthetic_dataset(*dir_ / "data", 4, 10);
  }
  static void TearDownTestSuite() { delete dir_; }
  // `centrist train` on the dataset into `model` with `flags`; returns the exit code.
  static int train(const std::string& flags, const std::string& model, std::string* output) {
    return run_command(centrist_cmd({"train -q --words 16 --seed 3 --train-per-class 6 --data", quote(*dir_ / "data"),
                                     "--out", quote(*dir_ / model), flags}),
                       output);
  }
  static testing::ScratchDir* dir_;
};
testing::ScratchDir* HikLinearCli::dir_ = nullptr;

TEST_F(HikLinearCli, TrainsPredictsAndReportsTheClassifier) {
  std::string output;
  ASSERT_EQ(train("--classifier hik-linear", "linear.cnt", &output), 0) << output;
  EXPECT_NE(output.find("held-out images (16)"), std::string::npos) << output;
  const Model m = Model::load(*dir_ / "linear.cnt");
  ASSERT_EQ(m.classifier().kind(), classifiers::ClassifierKind::hik_linear);
  const auto* svm = m.classifier().get_if<classifiers::HikLinearSvm>();
  ASSERT_NE(svm, nullptr);
  EXPECT_EQ(svm->params(), classifiers::HikLinearSvmParams{});
  EXPECT_GT(m.provenance().training_accuracy, 0.8);

  ASSERT_EQ(run_command("{ " + centrist_cmd({"model info --format json", quote(*dir_ / "linear.cnt")}) + " 2>/dev/null; }",
                        &output),
            0)
      << output;
  EXPECT_EQ(nlohmann::json::parse(output)["model"]["classifier"], "hik-linear");

  ASSERT_EQ(run_command("{ " + centrist_cmd({"predict -q --format csv --model", quote(*dir_ / "linear.cnt"),
                                              quote(*dir_ / "data")}) + " 2>/dev/null; }",
                        &output),
            0)
      << output;
  int correct = 0, rows = 0;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("file,", 0) == 0 || line.empty()) continue;
    ++rows;
    const std::string file = line.substr(0, line.find(','));
    const std::string cls = line.substr(line.find(',', line.find(',') + 1) + 1);
    correct += cls.rfind(fs::path(file).parent_path().filename().string() + ",", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(rows, 40) << output;
  EXPECT_GE(correct, 32) << output;
}

TEST_F(HikLinearCli, CrossValidatesItsC) {
  std::string output;
  ASSERT_EQ(train("--classifier hik-linear --C auto --cv-folds 3", "cv.cnt", &output), 0) << output;
  EXPECT_NE(output.find("cross-validation (3 folds"), std::string::npos) << output;
  const Model m = Model::load(*dir_ / "cv.cnt");
  const auto* svm = m.classifier().get_if<classifiers::HikLinearSvm>();
  ASSERT_NE(svm, nullptr);
  const std::size_t at = output.find("chose C = ");
  ASSERT_NE(at, std::string::npos) << output;
  EXPECT_DOUBLE_EQ(svm->params().C, std::stod(output.substr(at + 10)));
}

TEST_F(HikLinearCli, AutoKeepsTheExactSvmWhenItsGramMatrixFits) {
  std::string output;
  ASSERT_EQ(train("--classifier auto", "auto.cnt", &output), 0) << output;
  EXPECT_EQ(Model::load(*dir_ / "auto.cnt").classifier().kind(), classifiers::ClassifierKind::hik_svm);
  ASSERT_EQ(train("--classifier auto --encoder pact", "auto-pact.cnt", &output), 0) << output;
  EXPECT_EQ(Model::load(*dir_ / "auto-pact.cnt").classifier().kind(), classifiers::ClassifierKind::kernel_svm);
}

TEST_F(HikLinearCli, AutoWithAFixedCIsAClearError) {
  std::string output;
  EXPECT_EQ(train("--classifier auto --C 2", "bad.cnt", &output), 1) << output;
  EXPECT_NE(output.find("--classifier auto"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(*dir_ / "bad.cnt"));
}

}  // namespace
}  // namespace centrist
