// `centrist experiment --protocol` and `--select`, and `train --protocol`,
// on generated datasets: the paper's settings reach every configuration,
// both protocols pair up split by split, the published rate appears only for
// 15-scene's class names, and the selection chooses by cross-validation.
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace centrist {
namespace {
namespace fs = std::filesystem;
using testing::quote;
using testing::run_command;

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

class ProtocolCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("cli-protocol");
    testing::write_synthetic_dataset(*dir_ / "data", 4, 12, 96, 112, 7);
  }
  static void TearDownTestSuite() { delete dir_; }
  static int experiment(const std::string& args, const fs::path& out, std::string* output) {
    return run_command(testing::centrist_command("experiment", {"--data", quote(*dir_ / "data"),
                                                                "--splits 2 --train-per-class 6 --words 12 -q", args,
                                                                "--out", quote(out)}),
                       output);
  }
  static testing::ScratchDir* dir_;
};
testing::ScratchDir* ProtocolCli::dir_ = nullptr;

TEST_F(ProtocolCli, BothProtocolsSideBySideWithoutPublishedColumnOnOtherData) {
  const fs::path out = *dir_ / "both";
  std::string output;
  ASSERT_EQ(experiment("--configs bow-hik,pact-rbf --protocol both", out, &output), 0) << output;
  const nlohmann::json r = read_json(out / "report.json");
  EXPECT_EQ(r["dataset_is_15_scene"], false);
  ASSERT_EQ(r["configurations"].size(), 4u);
  std::set<std::string> seen;
  for (const auto& c : r["configurations"]) {
    seen.insert(c["name"].get<std::string>() + "/" + c["protocol"].get<std::string>());
    EXPECT_FALSE(c.contains("paper")) << "the published rate is for 15-scene only: " << c["name"];
    const auto& s = c["settings"];
    if (c["protocol"] == "paper") {
      EXPECT_EQ(s["mirror_training"], false);
      EXPECT_EQ(s["image_size"], "native");
      EXPECT_EQ(s["multiclass"], "one-vs-one");
      if (c["name"] == "bow-hik") {
        EXPECT_EQ(s["patch_normalization"], "l1");
        EXPECT_EQ(s["pyramid_normalization"], "none");  // libHIK's raw counts
        EXPECT_EQ(s["level_weighting"], "libhik");
        EXPECT_EQ(s["C"], 1.0);
      } else {
        EXPECT_EQ(s["kernel"], "rbf");
        EXPECT_EQ(s["probability_output"], true);
        EXPECT_EQ(s["gamma"], 0x1p-7);
        EXPECT_EQ(s["C"], 8.0);
      }
    } else {
      EXPECT_EQ(s["mirror_training"], true);
      EXPECT_EQ(s["image_size"], "auto");
    }
  }
  EXPECT_EQ(seen, (std::set<std::string>{"bow-hik/paper", "bow-hik/default", "pact-rbf/paper", "pact-rbf/default"}));
  ASSERT_EQ(r["protocol_comparisons"].size(), 2u);
  for (const auto& d : r["protocol_comparisons"]) EXPECT_EQ(d["default_minus_paper_protocol"]["pairs"], 2);
  const std::string md = read_text(out / "report.md");
  EXPECT_NE(md.find("| paper protocol | default protocol |"), std::string::npos) << md;
  EXPECT_EQ(md.find("published"), std::string::npos) << md;
}

// 15 classes named as 15-scene's (generated images): the published rates
// and their stds appear, with the verdicts.
TEST_F(ProtocolCli, PublishedColumnOnlyForTheFifteenSceneClasses) {
  const fs::path data = *dir_ / "scene15-names";
  testing::write_synthetic_dataset(data, 15, 7, 64, 64, 3);
  const char* names[15] = {"bedroom",   "CALsuburb",      "industrial", "kitchen",  "livingroom",
                           "MITcoast",  "MITforest",      "MIThighway", "MITinsidecity", "MITmountain",
                           "MITopencountry", "MITstreet", "MITtallbuilding", "PARoffice", "store"};
  int i = 0;
  std::vector<fs::path> folders;
  for (const auto& e : fs::directory_iterator(data)) folders.push_back(e.path());
  std::sort(folders.begin(), folders.end());
  for (const auto& f : folders) fs::rename(f, data / names[i++]);
  const fs::path out = *dir_ / "scene15-run";
  std::string output;
  ASSERT_EQ(run_command(testing::centrist_command("experiment", {"--data", quote(data), "--splits 2 --train-per-class 5",
                                                                 "--configs pact-rbf --protocol both -q --out", quote(out)}),
                        &output),
            0)
      << output;
  const nlohmann::json r = read_json(out / "report.json");
  EXPECT_EQ(r["dataset_is_15_scene"], true);
  for (const auto& c : r["configurations"]) {
    EXPECT_DOUBLE_EQ(c["paper"].get<double>(), 0.831);
    EXPECT_DOUBLE_EQ(c["paper_stddev"].get<double>(), 0.006);
  }
  const std::string md = read_text(out / "report.md");
  EXPECT_NE(md.find("| published | paper protocol vs published | default vs published |"), std::string::npos) << md;
  EXPECT_NE(md.find("83.10 +- 0.60"), std::string::npos) << md;
}

// The choice on each split is the candidate with the best cross-validated
// accuracy on that split's training images, whatever the test accuracies.
TEST_F(ProtocolCli, SelectChoosesByCrossValidationPerSplit) {
  const fs::path out = *dir_ / "select";
  std::string output;
  ASSERT_EQ(experiment("--configs bow-hik --select patch-norm=sqrt,l1 --cv-folds 3", out, &output), 0) << output;
  const nlohmann::json r = read_json(out / "report.json");
  EXPECT_EQ(r["selection_folds"], 3);
  ASSERT_EQ(r["configurations"].size(), 2u);
  EXPECT_EQ(r["configurations"][0]["name"], "bow-hik[patch-norm=sqrt]");
  EXPECT_EQ(r["configurations"][1]["candidate"], "patch-norm=l1");
  EXPECT_EQ(r["configurations"][1]["settings"]["patch_normalization"], "l1");
  ASSERT_EQ(r["selection"].size(), 1u);
  const auto& sel = r["selection"][0];
  ASSERT_EQ(sel["per_split"].size(), 2u);
  for (std::size_t s = 0; s < 2; ++s) {
    const double cv0 = r["configurations"][0]["splits"][s]["selection_cv_accuracy"];
    const double cv1 = r["configurations"][1]["splits"][s]["selection_cv_accuracy"];
    const std::size_t chosen = cv1 > cv0 ? 1 : 0;  // ties: the first candidate
    EXPECT_EQ(sel["per_split"][s]["chosen"], r["configurations"][chosen]["candidate"]) << s;
    EXPECT_DOUBLE_EQ(sel["per_split"][s]["test"].get<double>(),
                     100.0 * r["configurations"][chosen]["splits"][s]["mean_per_class_accuracy"].get<double>());
  }
  EXPECT_NE(read_text(out / "report.md").find("## Selection for bow-hik"), std::string::npos);
}

TEST_F(ProtocolCli, PaperProtocolRefusesFlagsItFixes) {
  std::string output;
  EXPECT_EQ(experiment("--configs bow-hik --protocol paper --no-mirror", *dir_ / "bad1", &output), 2) << output;
  EXPECT_NE(output.find("--no-mirror"), std::string::npos) << output;
  EXPECT_EQ(experiment("--configs bow-hik --protocol both --patch-norm sqrt", *dir_ / "bad2", &output), 2) << output;
  EXPECT_EQ(experiment("--configs bow-hik --select patch-norm=sqrt", *dir_ / "bad3", &output), 1) << output;
  EXPECT_NE(output.find("at least two values"), std::string::npos) << output;
  EXPECT_EQ(run_command(testing::centrist_command("train", {"--data", quote(*dir_ / "data"), "--protocol paper --C 4 --out",
                                                            quote(*dir_ / "m.cnt")}),
                        &output),
            2)
      << output;
}

TEST_F(ProtocolCli, TrainWithThePaperProtocol) {
  std::string output;
  const fs::path model = *dir_ / "paper.cnt";
  ASSERT_EQ(run_command(testing::centrist_command("train", {"--data", quote(*dir_ / "data"),
                                                            "--encoder pact --protocol paper -q --out", quote(model)}),
                        &output),
            0)
      << output;
  ASSERT_EQ(run_command(testing::centrist_command("model", {"info", quote(model)}), &output), 0) << output;
  EXPECT_NE(output.find("native"), std::string::npos) << output;
}

}  // namespace
}  // namespace centrist
