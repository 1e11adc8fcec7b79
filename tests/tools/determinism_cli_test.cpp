// Determinism through the CLI: the same command with the same seed gives
// byte-identical codebooks, feature files and model payloads, and the same
// experiment report, with --threads 1 and 2 and across runs.
// A model file holds provenance that legitimately differs between runs
// (ModelProvenance::created, a UTC timestamp, and stage_seconds, timings):
// models are compared by re-saving them with those two fields cleared (every
// other byte must match) and by their predictions.
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "classifiers/pipeline/model.hpp"
#include "support/test_support.hpp"
#include "tools/cli_test_util.hpp"

namespace centrist {
namespace {
namespace fs = std::filesystem;
using testing::run_command;
using testing::cli::centrist;
using testing::cli::quote;
using testing::cli::slurp;

class DeterminismCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("cli-determinism");
    testing::write_synthetic_dataset(*dir_ / "data", 3, 6, 96, 112, 41);
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path data() { return *dir_ / "data"; }
  // Runs `centrist <command> ... --threads t` three times (t = 1, 2, then 2
  // again) with `out` replaced by run-specific paths; returns those paths.
  static std::vector<fs::path> three_runs(const std::string& name, const std::string& command,
                                          const std::string& extension) {
    std::vector<fs::path> outs;
    const int threads[] = {1, 2, 2};
    for (int run = 0; run < 3; ++run) {
      const fs::path out = *dir_ / (name + "-" + std::to_string(run) + extension);
      std::string output;
      EXPECT_EQ(run_command(centrist({command, "--threads", std::to_string(threads[run]), "--out", quote(out)}),
                            &output),
                0)
          << output;
      outs.push_back(out);
    }
    return outs;
  }
  static testing::ScratchDir* dir_;
};
testing::ScratchDir* DeterminismCli::dir_ = nullptr;

void expect_same_bytes(const std::vector<fs::path>& files) {
  const std::string first = slurp(files[0]);
  EXPECT_FALSE(first.empty()) << files[0];
  for (std::size_t i = 1; i < files.size(); ++i) EXPECT_TRUE(slurp(files[i]) == first) << files[i] << " differs from " << files[0];
}

TEST_F(DeterminismCli, CodebooksAreByteIdentical) {
  for (const char* kernel : {"euclidean", "hik"}) {
    SCOPED_TRACE(kernel);
    expect_same_bytes(three_runs(std::string("words-") + kernel,
                                 "codebook -q --words 12 --seed 17 --kernel " + std::string(kernel) + " --data " +
                                     quote(data()),
                                 ".cnt"));
  }
}

TEST_F(DeterminismCli, FeatureFilesAreByteIdentical) {
  std::string output;
  ASSERT_EQ(run_command(centrist({"codebook -q --words 12 --seed 3 --data", quote(data()), "--out",
                                  quote(*dir_ / "enc-words.cnt")}),
                        &output),
            0)
      << output;
  for (const char* extension : {".cfeat", ".csv"}) {
    SCOPED_TRACE(extension);
    expect_same_bytes(three_runs("features", "encode -q --codebook " + quote(*dir_ / "enc-words.cnt") + " --data " +
                                                 quote(data()),
                                 extension));
  }
}

// The model re-saved with its timestamp and timings cleared.
std::string payload(const fs::path& file) {
  const Model m = Model::load(file);
  ModelProvenance p = m.provenance();
  p.created.clear();
  p.stage_seconds.clear();
  const Model cleared = m.bow() ? Model::bag_of_words(*m.bow(), m.classifier(), m.class_names(), p)
                                : Model::spatial_pact(*m.pact(), m.classifier(), m.class_names(), p);
  const fs::path tmp = fs::path(file).replace_extension(".payload");
  cleared.save(tmp);
  return slurp(tmp);
}

TEST_F(DeterminismCli, ModelsHaveIdenticalPayloadsAndPredictions) {
  for (const char* encoder : {"bow", "pact"}) {
    SCOPED_TRACE(encoder);
    const std::vector<fs::path> models = three_runs(
        std::string("model-") + encoder,
        "train -q --encoder " + std::string(encoder) + " --words 12 --seed 5 --train-per-class 4 --data " + quote(data()),
        ".cnt");
    const std::string first = payload(models[0]);
    std::string first_predictions;
    for (std::size_t i = 0; i < models.size(); ++i) {
      EXPECT_TRUE(payload(models[i]) == first) << models[i];
      std::string predictions;
      ASSERT_EQ(run_command(centrist({"predict -q --format csv --top 3 --model", quote(models[i]), quote(data())}),
                            &predictions),
                0)
          << predictions;
      if (i == 0) first_predictions = predictions;
      EXPECT_EQ(predictions, first_predictions) << models[i];
    }
    EXPECT_GT(std::count(first_predictions.begin(), first_predictions.end(), '\n'), 18);
  }
}

// report.json without the fields that hold timings or the thread count.
nlohmann::json without_timings(nlohmann::json j) {
  j.erase("total_seconds");
  j.erase("stage_seconds");
  j.erase("threads");
  for (auto& c : j["configurations"])
    for (auto& s : c["splits"]) s.erase("stage_seconds");
  return j;
}

TEST_F(DeterminismCli, ExperimentReportsAreIdentical) {
  std::vector<nlohmann::json> reports;
  std::vector<std::string> confusion;
  const int threads[] = {1, 2, 2};
  for (int run = 0; run < 3; ++run) {
    const fs::path out = *dir_ / ("experiment-" + std::to_string(run));
    std::string output;
    ASSERT_EQ(run_command(centrist({"experiment -q --configs bow-hik,pact-rbf --splits 2 --train-per-class 3 --words 12",
                                    "--seed 8 --data", quote(data()), "--threads", std::to_string(threads[run]),
                                    "--out", quote(out)}),
                          &output),
              0)
        << output;
    std::ifstream in(out / "report.json");
    reports.push_back(without_timings(nlohmann::json::parse(in)));
    confusion.push_back(slurp(out / "confusion.csv"));
  }
  ASSERT_EQ(reports[0]["configurations"].size(), 2u);
  for (int run = 1; run < 3; ++run) {
    EXPECT_EQ(reports[run], reports[0]) << reports[run].dump(1) << "\n---\n" << reports[0].dump(1);
    EXPECT_EQ(confusion[run], confusion[0]);
  }
}

}  // namespace
}  // namespace centrist
