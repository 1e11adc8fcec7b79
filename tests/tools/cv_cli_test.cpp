// `--C auto` (cross-validated C) in `centrist train` and `centrist
// experiment` on generated datasets: the choice is printed, stored in the
// model and in report.json; `--c` is an alias; bad values are clear errors.
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "classifiers/pipeline/model.hpp"
#include "support/test_support.hpp"

namespace centrist {
namespace {
namespace fs = std::filesystem;
using testing::run_command;

using centrist::testing::quote;

// `centrist <args...>`.
std::string centrist_cmd(std::initializer_list<std::string> args) { return centrist::testing::centrist_command("", args); }

// The C printed in "cross-validation (...) chose C = <value>", or -1.
double printed_choice(const std::string& output) {
  std::smatch m;
  if (!std::regex_search(output, m, std::regex(R"(chose C = ([0-9.e+-]+))"))) return -1;
  return std::stod(m[1].str());
}

// Lines of the table (after the "chose" line): one per grid point.
int table_rows(const std::string& output) {
  std::istringstream in(output.substr(output.find("chose C")));
  std::string line;
  std::getline(in, line);  // the "chose" line
  std::getline(in, line);  // header
  int rows = 0;
  while (std::getline(in, line) && (line.rfind("  ", 0) == 0 || line.rfind("* ", 0) == 0)) ++rows;
  return rows;
}

class CvCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("cli-cv");
    testing::write_synthetic_dataset(*dir_ / "data", 4, 12);
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string train(const std::string& extra, const std::string& model, int* code) {
    std::string output;
    *code = run_command(centrist_cmd({"train -q --data", quote(*dir_ / "data"), "--out", quote(*dir_ / model), "--seed 4",
                                      extra}),
                        &output);
    return output;
  }
  static testing::ScratchDir* dir_;
};
testing::ScratchDir* CvCli::dir_ = nullptr;

TEST_F(CvCli, TrainAutoPrintsAndStoresTheChosenC) {
  int code = -1;
  const std::string output = train("--words 16 --C auto", "auto.cnt", &code);
  ASSERT_EQ(code, 0) << output;
  EXPECT_NE(output.find("cross-validation (5 folds"), std::string::npos) << output;
  const double chosen = printed_choice(output);
  ASSERT_GT(chosen, 0) << output;
  EXPECT_EQ(table_rows(output), 11) << "the HIK grid 2^-2 .. 2^8\n" << output;
  const Model m = Model::load(*dir_ / "auto.cnt");
  const auto* svm = m.classifier().get_if<classifiers::HikSvm>();
  ASSERT_NE(svm, nullptr);
  EXPECT_DOUBLE_EQ(svm->params().C, chosen) << output;
  EXPECT_TRUE(m.provenance().stage_seconds.count("cross-validation")) << output;
  // The same seed chooses the same C.
  const std::string again = train("--words 16 --C auto --threads 1", "again.cnt", &code);
  ASSERT_EQ(code, 0) << again;
  EXPECT_EQ(printed_choice(again), chosen);
}

TEST_F(CvCli, LowerCaseAliasAndFixedGammaSearchesCOnly) {
  int code = -1;
  std::string output = train("--words 16 --c 2", "fixed.cnt", &code);
  ASSERT_EQ(code, 0) << output;
  EXPECT_EQ(output.find("cross-validation"), std::string::npos) << output;
  EXPECT_DOUBLE_EQ(Model::load(*dir_ / "fixed.cnt").classifier().get_if<classifiers::HikSvm>()->params().C, 2.0);

  output = train("--encoder pact --gamma 0.01 --c auto --cv-folds 3", "pact.cnt", &code);
  ASSERT_EQ(code, 0) << output;
  EXPECT_NE(output.find("cross-validation (3 folds"), std::string::npos) << output;
  EXPECT_NE(output.find("gamma = 0.01 "), std::string::npos) << "gamma given: kept\n" << output;
  EXPECT_EQ(table_rows(output), 5) << "the RBF C grid only\n" << output;
  const Model pact = Model::load(*dir_ / "pact.cnt");
  const auto* rbf = pact.classifier().get_if<classifiers::KernelSvm>();
  ASSERT_NE(rbf, nullptr);
  EXPECT_DOUBLE_EQ(rbf->params().kernel.gamma, 0.01);
  EXPECT_DOUBLE_EQ(rbf->params().C, printed_choice(output));
}

TEST_F(CvCli, BadValuesAreClearErrors) {
  int code = -1;
  std::string output = train("--C often", "bad.cnt", &code);
  EXPECT_NE(code, 0);
  EXPECT_NE(output.find("auto"), std::string::npos) << output;
  output = train("--classifier 1nn --C auto", "bad.cnt", &code);
  EXPECT_NE(code, 0);
  EXPECT_NE(output.find("no C"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(*dir_ / "bad.cnt"));
}

TEST_F(CvCli, ExperimentAutoStoresTheTablePerSplit) {
  const fs::path out = *dir_ / "experiment";
  std::string output;
  ASSERT_EQ(run_command(centrist_cmd({"experiment --data", quote(*dir_ / "data"),
                                      "--splits 1 --train-per-class 8 --configs bow-hik,pact-rbf,pact-1nn --words 16",
                                      "--C auto --out", quote(out)}),
                        &output),
            0)
      << output;
  // The choice is noted as it is made (progress lines on stderr).
  EXPECT_TRUE(std::regex_search(output, std::regex(R"(bow-hik: cross-validation chose C = [0-9.e+-]+ \()"))) << output;
  EXPECT_TRUE(std::regex_search(output, std::regex(R"(pact-rbf: cross-validation chose C = [0-9.e+-]+, gamma = )"))) << output;
  std::ifstream in(out / "report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  ASSERT_EQ(report["configurations"].size(), 3u);
  const auto& hik = report["configurations"][0];
  const auto& rbf = report["configurations"][1];
  const auto& nn = report["configurations"][2];
  EXPECT_EQ(hik["settings"]["C"], "auto");
  const auto& hik_cv = hik["splits"][0]["cross_validation"];
  EXPECT_EQ(hik_cv["folds"], 5);
  EXPECT_EQ(hik_cv["grid"].size(), 11u);
  bool found = false;
  for (const auto& p : hik_cv["grid"]) found = found || p["C"] == hik_cv["chosen_C"];
  EXPECT_TRUE(found) << hik_cv.dump();
  const auto& rbf_cv = rbf["splits"][0]["cross_validation"];
  EXPECT_EQ(rbf_cv["grid"].size(), 15u) << "5 C x 3 gamma";
  EXPECT_GT(rbf_cv["chosen_gamma"].get<double>(), 0.0);
  EXPECT_FALSE(nn["splits"][0].contains("cross_validation")) << "1-NN has no C";
  EXPECT_TRUE(hik["splits"][0]["stage_seconds"].contains("cross-validation"));
  std::ifstream md_in(out / "report.md");
  const std::string md((std::istreambuf_iterator<char>(md_in)), {});
  EXPECT_NE(md.find("Cross-validation of bow-hik"), std::string::npos) << md;
}

}  // namespace
}  // namespace centrist
