// `centrist bench` on a small generated dataset: every requested stage is
// measured and reported (JSON, table, chart), --stages restricts the stages,
// and bad options are usage errors. Times are only checked to be positive:
// speed is never asserted in tests.
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/dense_grid.hpp"
#include "support/test_support.hpp"

namespace centrist {
namespace {
namespace fs = std::filesystem;
using testing::run_command;

using centrist::testing::quote;

// `centrist bench` with the given arguments.
std::string bench_cmd(std::initializer_list<std::string> args) { return centrist::testing::centrist_command("bench", args); }

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

std::vector<std::string> stage_names(const nlohmann::json& report) {
  std::vector<std::string> names;
  for (const auto& s : report["stages"]) names.push_back(s["name"].get<std::string>());
  return names;
}

constexpr int kClasses = 3, kPerClass = 4, kRows = 96, kCols = 112;

class BenchCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("cli-bench");
    testing::write_synthetic_dataset(*dir_ / "data", kClasses, kPerClass, kRows, kCols, 3);
  }
  static void TearDownTestSuite() { delete dir_; }
  // A tiny, quick configuration; `extra` adds or overrides options.
  static int run(const std::string& extra, std::string* output) {
    return run_command(bench_cmd({"--data", quote(*dir_ / "data"), "--repeat 1 --warmup 0 --words 8 -q", extra}),
                       output);
  }
  static testing::ScratchDir* dir_;
};
testing::ScratchDir* BenchCli::dir_ = nullptr;

TEST_F(BenchCli, EveryStageIsMeasuredAndReported) {
  const fs::path out = *dir_ / "all";
  std::string output;
  ASSERT_EQ(run("--threads 1,2 --out " + quote(out), &output), 0) << output;
  // The terminal table has a row per stage and thread count.
  EXPECT_NE(output.find("speed-up"), std::string::npos) << output;
  EXPECT_NE(output.find("encode"), std::string::npos) << output;

  const nlohmann::json report = read_json(out / "bench.json");
  EXPECT_EQ(stage_names(report),
            (std::vector<std::string>{"decode", "describe", "codebook", "encode", "train", "predict", "pact", "deploy"}));
  const std::size_t images = kClasses * kPerClass;
  const std::size_t patches = images * static_cast<std::size_t>(core::patches_along(kCols, core::DenseParams{}) *
                                                                core::patches_along(kRows, core::DenseParams{}));
  EXPECT_EQ(report["images"], images);
  EXPECT_EQ(report["train_images"], images / 2);  // the 1st and 3rd image of each class
  EXPECT_EQ(report["test_images"], images / 2);
  EXPECT_EQ(report["patches"], patches);
  EXPECT_EQ(report["settings"]["repeat"], 1);
  EXPECT_GT(report["codebook_patches"].get<std::size_t>(), 8u);
  for (const auto& stage : report["stages"]) {
    const std::string name = stage["name"];
    SCOPED_TRACE(name);
    ASSERT_EQ(stage["runs"].size(), 2u);
    EXPECT_EQ(stage["runs"][0]["threads"], 1);
    EXPECT_EQ(stage["runs"][1]["threads"], 2);
    const bool whole_set = name == "codebook" || name == "train";
    EXPECT_EQ(stage["images"], name == "decode" || name == "describe" || name == "encode" || name == "pact"
                                   ? images
                                   : images / 2);
    if (name == "describe" || name == "encode") {
      EXPECT_EQ(stage["patches"], patches);
    }
    for (const auto& run : stage["runs"]) {
      ASSERT_EQ(run["seconds"]["repetitions"].size(), 1u);
      const double median = run["seconds"]["median"];
      EXPECT_GT(median, 0.0);
      EXPECT_LE(run["seconds"]["min"].get<double>(), median);
      EXPECT_GE(run["seconds"]["max"].get<double>(), median);
      EXPECT_GT(run["images_per_second"].get<double>(), 0.0);
      EXPECT_GT(run["speedup"].get<double>(), 0.0);
      EXPECT_GT(run["peak_memory_bytes"].get<double>(), 0.0);
      if (whole_set) {
        EXPECT_TRUE(run["latency_seconds"].is_null());
      } else {
        const double lat = run["latency_seconds"]["median"];
        EXPECT_GT(lat, 0.0);
        EXPECT_GE(run["latency_seconds"]["p95"].get<double>(), lat);
        EXPECT_LE(lat, median);  // one image never takes longer than the whole run
      }
    }
  }
  // The speed-up is against the smallest thread count.
  EXPECT_DOUBLE_EQ(report["stages"][0]["runs"][0]["speedup"].get<double>(), 1.0);

  const cv::Mat chart = cv::imread((out / "bench.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(chart.empty());
  EXPECT_GT(chart.cols, 400);
  EXPECT_GT(chart.rows, 300);
}

TEST_F(BenchCli, StagesRestrictWhatIsMeasuredAndJsonGoesToStdout) {
  const fs::path out = *dir_ / "two";
  std::string output;
  ASSERT_EQ(run("--stages predict,decode --threads 1 --format json --images 6", &output), 0) << output;
  const nlohmann::json report = nlohmann::json::parse(output);  // -q: stdout holds only the JSON
  EXPECT_EQ(stage_names(report), (std::vector<std::string>{"decode", "predict"}));  // pipeline order
  EXPECT_EQ(report["images"], 6);
  EXPECT_EQ(report["stages"][1]["images"], 3);
  ASSERT_EQ(report["stages"][0]["runs"].size(), 1u);
  EXPECT_FALSE(fs::exists(out));  // no --out: nothing written
}

TEST_F(BenchCli, DeployMeasuresAGivenModelFile) {
  const fs::path model = *dir_ / "deploy.cmodel";
  std::string output;
  ASSERT_EQ(run_command(centrist::testing::centrist_command(
                            "train", {"-q --words 8 --data", quote(*dir_ / "data"), "--out", quote(model)}),
                        &output),
            0)
      << output;
  ASSERT_EQ(run("--stages deploy --threads 1 --format json --model " + quote(model), &output), 0) << output;
  const nlohmann::json report = nlohmann::json::parse(output);
  ASSERT_EQ(stage_names(report), (std::vector<std::string>{"deploy"}));
  const auto& deploy = report["stages"][0]["runs"][0];
  EXPECT_GT(deploy["seconds"]["median"].get<double>(), 0.0);  // loading and the first prediction
  EXPECT_GT(deploy["latency_seconds"]["median"].get<double>(), 0.0);

  // A model file that is not one is named.
  std::ofstream(*dir_ / "not-a-model.cmodel") << "hello";
  EXPECT_EQ(run("--stages deploy --threads 1 -q --model " + quote(*dir_ / "not-a-model.cmodel"), &output), 1);
  EXPECT_NE(output.find("not-a-model.cmodel"), std::string::npos) << output;
}

TEST_F(BenchCli, BadOptionsAreUsageErrors) {
  const fs::path out = *dir_ / "bad";
  struct Case {
    std::string options, message;
  };
  for (const Case& c : {Case{"--stages decode,bogus", "unknown stage 'bogus'"}, Case{"--threads 1,0", "--threads"},
                        Case{"--repeat 0", "--repeat"}, Case{"--stages decode, ", "empty stage"}}) {
    SCOPED_TRACE(c.options);
    std::string output;
    EXPECT_EQ(run(c.options + " --out " + quote(out), &output), 2) << output;
    EXPECT_NE(output.find(c.message), std::string::npos) << output;
    EXPECT_FALSE(fs::exists(out / "bench.json"));
  }
  // Too few images per class for training is a clear runtime error.
  std::string output;
  EXPECT_EQ(run("--stages train --images 4", &output), 1) << output;
  EXPECT_NE(output.find("at least 2 per class"), std::string::npos) << output;
}

}  // namespace
}  // namespace centrist
