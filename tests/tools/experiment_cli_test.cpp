// `centrist experiment`: the random-split protocol on a generated dataset
// (reports, determinism over seeds and threads) and a reduced real run on
// 15-scene when it is present.
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "support/test_support.hpp"

namespace centrist {
namespace {
namespace fs = std::filesystem;
using testing::run_command;

using centrist::testing::quote;

// `centrist experiment` with the given arguments.
std::string experiment_cmd(std::initializer_list<std::string> args) { return centrist::testing::centrist_command("experiment", args); }

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

// Accuracies of every configuration and split of a report, in order.
std::vector<double> accuracies(const nlohmann::json& report) {
  std::vector<double> out;
  for (const auto& c : report["configurations"]) {
    out.push_back(c["mean_per_class_accuracy"].get<double>());
    for (const auto& s : c["splits"]) {
      out.push_back(s["mean_per_class_accuracy"].get<double>());
      out.push_back(s["overall_accuracy"].get<double>());
      for (double a : s["per_class_accuracy"]) out.push_back(a);
    }
  }
  return out;
}

class ExperimentCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("cli-experiment");
    testing::write_synthetic_dataset(*dir_ / "data", 5, 16, 96, 112, 5);
  }
  static void TearDownTestSuite() { delete dir_; }
  // Runs the synthetic experiment into `out`; returns the exit code.
  static int run(const fs::path& out, const std::string& extra, std::string* output) {
    return run_command(experiment_cmd({"--data", quote(*dir_ / "data"), "--splits 2 --train-per-class 8",
                                       "--configs bow-hik,pact-rbf --words 16 -q --out", quote(out), extra}),
                       output);
  }
  static testing::ScratchDir* dir_;
};
testing::ScratchDir* ExperimentCli::dir_ = nullptr;

TEST_F(ExperimentCli, SyntheticRunWritesEveryReport) {
  const fs::path out = *dir_ / "run";
  std::string output;
  ASSERT_EQ(run(out, "--seed 3", &output), 0) << output;
  const nlohmann::json report = read_json(out / "report.json");
  EXPECT_EQ(report["splits"], 2);
  EXPECT_EQ(report["train_per_class"], 8);
  EXPECT_EQ(report["seed"], 3);
  EXPECT_EQ(report["images"], 80);
  EXPECT_TRUE(report["unusable_images"].empty());
  ASSERT_EQ(report["split_seeds"].size(), 2u);
  EXPECT_NE(report["split_seeds"][0], report["split_seeds"][1]);
  ASSERT_EQ(report["configurations"].size(), 2u);
  EXPECT_EQ(report["configurations"][0]["name"], "bow-hik");
  EXPECT_EQ(report["configurations"][1]["name"], "pact-rbf");
  EXPECT_EQ(report["configurations"][0]["settings"]["words"], 16);
  EXPECT_EQ(report["configurations"][0]["settings"]["encoder"], "bow");
  EXPECT_EQ(report["configurations"][1]["settings"]["encoder"], "pact");
  EXPECT_EQ(report["configurations"][0]["settings"]["kmeans_tolerance"], 1e-3);
  EXPECT_EQ(report["configurations"][1]["settings"]["multiclass"], "one-vs-one");
  EXPECT_EQ(report["configurations"][1]["settings"]["probability_output"], true);
  for (const auto& c : report["configurations"]) {
    EXPECT_EQ(c["settings"]["mirror_training"], true) << c["name"];
    ASSERT_EQ(c["splits"].size(), 2u) << c.dump();
    double sum = 0;
    for (std::size_t s = 0; s < 2; ++s) {
      const auto& split = c["splits"][s];
      EXPECT_EQ(split["seed"], report["split_seeds"][s]);
      const double acc = split["mean_per_class_accuracy"].get<double>();
      EXPECT_GT(acc, 0.6) << c["name"] << " split " << s;  // chance: 0.2
      EXPECT_LE(acc, 1.0);
      EXPECT_EQ(split["per_class_accuracy"].size(), 5u);
      sum += acc;
    }
    EXPECT_NEAR(c["mean_per_class_accuracy"].get<double>(), sum / 2, 1e-12);
    EXPECT_GE(c["stddev"].get<double>(), 0.0);
  }
  // The table on stdout names both configurations.
  EXPECT_NE(output.find("bow-hik"), std::string::npos) << output;
  EXPECT_NE(output.find("pact-rbf"), std::string::npos) << output;

  std::ifstream md_in(out / "report.md");
  const std::string md((std::istreambuf_iterator<char>(md_in)), {});
  EXPECT_NE(md.find("| bow-hik"), std::string::npos) << md;
  EXPECT_NE(md.find("| pact-rbf"), std::string::npos) << md;
  const cv::Mat png = cv::imread((out / "confusion.png").string());
  EXPECT_FALSE(png.empty());
  std::ifstream csv_in(out / "confusion.csv");
  std::vector<std::string> rows;
  for (std::string line; std::getline(csv_in, line);)
    if (!line.empty()) rows.push_back(line);
  ASSERT_GE(rows.size(), 6u);  // header + one row per class
  for (const char* name : {"class0", "class4"}) EXPECT_NE(rows[0].find(name), std::string::npos) << rows[0];
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

// --no-mirror, --svm-probability off and --kmeans-tolerance reach every
// configuration they apply to and are recorded (their effect on training is
// tested in the pipeline's tests; the synthetic classes are 100% either way).
TEST_F(ExperimentCli, OverridesAreAppliedAndRecorded) {
  std::string output;
  ASSERT_EQ(run(*dir_ / "defaults", "--seed 4", &output), 0) << output;
  ASSERT_EQ(run(*dir_ / "overrides", "--seed 4 --no-mirror --svm-probability off --kmeans-tolerance 0.01", &output), 0)
      << output;
  const nlohmann::json defaults = read_json(*dir_ / "defaults" / "report.json");
  const nlohmann::json overrides = read_json(*dir_ / "overrides" / "report.json");
  for (const auto& c : overrides["configurations"]) EXPECT_EQ(c["settings"]["mirror_training"], false) << c["name"];
  EXPECT_EQ(overrides["configurations"][0]["settings"]["kmeans_tolerance"], 0.01);
  EXPECT_EQ(overrides["configurations"][1]["settings"]["probability_output"], false);
  EXPECT_EQ(defaults["configurations"][1]["settings"]["probability_output"], true);
}

TEST_F(ExperimentCli, SameSeedSameAccuraciesWhateverTheThreads) {
  std::vector<double> runs[3];
  const char* extras[3] = {"--seed 4 --threads 2", "--seed 4 --threads 2", "--seed 4 --threads 1"};
  for (int r = 0; r < 3; ++r) {
    const fs::path out = *dir_ / ("det" + std::to_string(r));
    std::string output;
    ASSERT_EQ(run(out, extras[r], &output), 0) << output;
    runs[r] = accuracies(read_json(out / "report.json"));
  }
  ASSERT_EQ(runs[0].size(), 2u * (1 + 2 * (2 + 5)));
  EXPECT_EQ(runs[0], runs[1]) << "same seed, same threads";
  EXPECT_EQ(runs[0], runs[2]) << "1 vs 2 threads";
}

TEST_F(ExperimentCli, AnotherSeedAnotherSplit) {
  std::string output;
  ASSERT_EQ(run_command(experiment_cmd({"--data", quote(*dir_ / "data"), "--splits 1 --train-per-class 8",
                                        "--configs bow-hik --words 16 -q --seed 5 --out", quote(*dir_ / "s5")}),
                        &output),
            0)
      << output;
  ASSERT_EQ(run_command(experiment_cmd({"--data", quote(*dir_ / "data"), "--splits 1 --train-per-class 8",
                                        "--configs bow-hik --words 16 -q --seed 6 --out", quote(*dir_ / "s6")}),
                        &output),
            0)
      << output;
  EXPECT_NE(read_json(*dir_ / "s5" / "report.json")["split_seeds"], read_json(*dir_ / "s6" / "report.json")["split_seeds"]);
}

TEST_F(ExperimentCli, BadArgumentsAreClearErrors) {
  std::string output;
  EXPECT_EQ(run_command(experiment_cmd({"--data", quote(*dir_ / "data"), "--configs bow-sift -q --out",
                                        quote(*dir_ / "bad1")}),
                        &output),
            1)
      << output;
  EXPECT_NE(output.find("bow-sift"), std::string::npos) << output;
  EXPECT_EQ(run_command(experiment_cmd({"--data", quote(*dir_ / "data"), "--configs bow-hik --train-per-class 16 -q --out",
                                        quote(*dir_ / "bad2")}),
                        &output),
            1)
      << output;
  EXPECT_NE(output.find("train-per-class"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(*dir_ / "bad2" / "report.json"));
  EXPECT_EQ(run_command(experiment_cmd({"--data", quote(*dir_ / "missing-data"), "-q --out", quote(*dir_ / "bad3")}),
                        &output),
            1)
      << output;
  EXPECT_NE(output.find("missing-data"), std::string::npos) << output;
  // indoor/outdoor needs the 15-scene class names.
  EXPECT_EQ(run_command(experiment_cmd({"--data", quote(*dir_ / "data"), "--configs indoor-outdoor --train-per-class 8",
                                        "--splits 1 -q --out", quote(*dir_ / "bad4")}),
                        &output),
            1)
      << output;
  EXPECT_NE(output.find("15-scene"), std::string::npos) << output;
}

// A reduced real run: one split, 30 training images per class, K = 100.
TEST(ExperimentCliScene15, ReducedBowHikRunIsAccurate) {
  CENTRIST_REQUIRE_SCENE15(root);
  testing::ScratchDir dir("cli-experiment-scene15");
  std::string output;
  ASSERT_EQ(run_command(experiment_cmd({"--data", quote(root), "--configs bow-hik --splits 1 --train-per-class 30",
                                        "--words 100 -q --seed 1 --out", quote(dir / "out")}),
                        &output),
            0)
      << output;
  const nlohmann::json report = read_json(dir / "out" / "report.json");
  ASSERT_EQ(report["configurations"].size(), 1u);
  const auto& c = report["configurations"][0];
  EXPECT_EQ(c["settings"]["words"], 100);
  ASSERT_EQ(c["splits"].size(), 1u);
  EXPECT_EQ(c["splits"][0]["per_class_accuracy"].size(), 15u);
  EXPECT_GT(c["mean_per_class_accuracy"].get<double>(), 0.55) << output;
}

}  // namespace
}  // namespace centrist
