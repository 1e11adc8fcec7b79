// The `centrist` commands under `mpirun --oversubscribe -np 2` and `-np 3`
// on generated datasets: every output must be byte for byte the output of
// one process (reports: apart from their timings), and a failing rank must
// end the job with no output file. Registered only with CENTRIST_MPI.
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "support/test_support.hpp"
#include "tools/cli_test_util.hpp"

namespace centrist {
namespace {
namespace fs = std::filesystem;
using testing::cli::has_temporary_file;
using testing::cli::slurp;
using testing::quote;
using testing::run_command;

// mpirun with `ranks` processes on this machine, allowed as root (CI
// containers). Under the sanitizers, Open MPI's own allocations at exit are
// not ours to report: leak checking is off for the ranks.
std::string mpirun(int ranks) {
  return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ASAN_OPTIONS=\"$ASAN_OPTIONS:detect_leaks=0\" " +
         std::string(CENTRIST_MPIEXEC) + " --oversubscribe -np " + std::to_string(ranks) + " ";
}

// `centrist <args>` on `ranks` processes; ranks = 1: the plain program, no mpirun.
std::string ranks_command(int ranks, std::initializer_list<std::string> args) {
  const std::string plain = testing::centrist_command("", args);
  return ranks == 1 ? plain : mpirun(ranks) + plain;
}

class MpiCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("cli-mpi");
    // 4 classes x 7 images: the blocks of 2 and 3 ranks split classes.
    testing::write_synthetic_dataset(data(), 4, 7, 96, 112, 41);
    std::string out;
    ASSERT_EQ(run_command(ranks_command(1, {"codebook -q --words 12 --data", quote(data()), "--out", quote(words())}), &out), 0) << out;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path data() { return *dir_ / "data"; }
  static fs::path words() { return *dir_ / "words.cnt"; }
  static fs::path file(const std::string& name) { return *dir_ / name; }
  static testing::ScratchDir* dir_;
};
testing::ScratchDir* MpiCli::dir_ = nullptr;

TEST_F(MpiCli, CodebookIsByteIdenticalOnOneTwoAndThreeRanks) {
  for (const std::string kernel : {"euclidean", "hik"}) {
    std::string one;
    for (int ranks : {1, 2, 3}) {
      const fs::path out = file("cb-" + kernel + "-" + std::to_string(ranks) + ".cnt");
      std::string log;
      ASSERT_EQ(run_command(ranks_command(ranks, {"codebook -q --words 20 --threads 1 --kernel", kernel, "--data",
                                                  quote(data()), "--out", quote(out)}), &log), 0) << log;
      if (ranks == 1) one = slurp(out);
      EXPECT_FALSE(one.empty());
      EXPECT_EQ(slurp(out), one) << kernel << " on " << ranks << " ranks";
    }
  }
}

TEST_F(MpiCli, EncodeAndDescribeAreByteIdentical) {
  std::string features, stats;
  // The default limit (one batch) and limits of about one image per batch
  // (docs/streaming.md: encode deals each round's images in turn, describe
  // batches each rank's shard), every result compared with one process's.
  for (const auto& [encode_limit, describe_limit] :
       std::vector<std::pair<std::string, std::string>>{{"", ""}, {"--memory-limit 65M", "--memory-limit 64.5M"}}) {
    for (int ranks : {1, 2, 3}) {
      SCOPED_TRACE(std::to_string(ranks) + " ranks " + encode_limit);
      const fs::path out = file("features-" + std::to_string(ranks) + ".cfeat");
      std::string log;
      ASSERT_EQ(run_command(ranks_command(ranks, {"encode -q --codebook", quote(words()), "--data", quote(data()),
                                                  "--out", quote(out), encode_limit}), &log), 0) << log;
      const fs::path json = file("describe-" + std::to_string(ranks) + ".json");
      ASSERT_EQ(run_command("{ " + ranks_command(ranks, {"describe -q --format json --data", quote(data()),
                                                         describe_limit}) + " > " + quote(json) + "; }", &log), 0)
          << log;
      nlohmann::json j = nlohmann::json::parse(slurp(json));
      j.erase("seconds");
      j.erase("images_per_second");
      if (features.empty()) {
        features = slurp(out);
        stats = j.dump();
      }
      EXPECT_EQ(slurp(out), features);
      EXPECT_EQ(j.dump(), stats);
    }
  }
}

TEST_F(MpiCli, PredictPrintsTheSameLines) {
  const fs::path model = file("model.cnt");
  std::string log;
  ASSERT_EQ(run_command(ranks_command(1, {"train -q --no-mirror --words 12 --data", quote(data()), "--out", quote(model)}), &log), 0) << log;
  std::string one;
  for (int ranks : {1, 2, 3}) {
    const fs::path csv = file("predict-" + std::to_string(ranks) + ".csv");
    ASSERT_EQ(run_command("{ " + ranks_command(ranks, {"predict -q --top 2 --format csv -m", quote(model), quote(data())}) +
                          " > " + quote(csv) + "; }", &log), 0) << log;
    if (ranks == 1) one = slurp(csv);
    EXPECT_GT(one.size(), 100u);
    EXPECT_EQ(slurp(csv), one) << ranks << " ranks";
  }
}

// report.json without the timings.
std::string report_without_timings(const fs::path& folder) {
  nlohmann::json j = nlohmann::json::parse(slurp(folder / "report.json"));
  j.erase("total_seconds");
  j.erase("stage_seconds");
  for (auto& c : j["configurations"])
    for (auto& s : c["splits"]) s.erase("stage_seconds");
  return j.dump(1);
}

TEST_F(MpiCli, ExperimentReportIsTheSameApartFromTimings) {
  std::string one, confusion;
  for (int ranks : {1, 2, 3}) {
    const fs::path out = file("experiment-" + std::to_string(ranks));
    std::string log;
    ASSERT_EQ(run_command(ranks_command(ranks, {"experiment -q --configs bow-hik,pact-linear --splits 2 --train-per-class 4",
                                                "--words 12 --threads 1 --data", quote(data()), "--out", quote(out)}), &log), 0)
        << log;
    if (ranks == 1) {
      one = report_without_timings(out);
      confusion = slurp(out / "confusion.csv");
    }
    EXPECT_EQ(report_without_timings(out), one) << ranks << " ranks";
    EXPECT_EQ(slurp(out / "confusion.csv"), confusion) << ranks << " ranks";
  }
}

// A broken image in the block of rank 1: the job reports it as one process
// does (file and problem named, status 3) and writes the same features.
TEST_F(MpiCli, BrokenImageOnRankOneIsReportedAsByOneProcess) {
  const fs::path broken = file("broken");
  fs::remove_all(broken);
  fs::copy(data(), broken, fs::copy_options::recursive);
  // 28 images: rank 1 of 2 holds images 14..27 (classes 2 and 3).
  std::vector<fs::path> classes;
  for (const auto& e : fs::directory_iterator(broken)) classes.push_back(e.path());
  std::sort(classes.begin(), classes.end());
  std::vector<fs::path> images;
  for (const auto& e : fs::directory_iterator(classes[3])) images.push_back(e.path());
  std::sort(images.begin(), images.end());
  const fs::path victim = images[2];
  testing::cli::write_bytes(victim, "not an image");
  std::string one;
  for (int ranks : {1, 2}) {
    const fs::path out = file("broken-" + std::to_string(ranks) + ".cfeat");
    std::string log;
    EXPECT_EQ(run_command(ranks_command(ranks, {"encode -q --codebook", quote(words()), "--data", quote(broken), "--out",
                                                quote(out)}), &log), 3) << log;
    EXPECT_NE(log.find(victim.filename().string()), std::string::npos) << log;
    if (ranks == 1) one = slurp(out);
    EXPECT_EQ(slurp(out), one);
  }
}

// Rank 1 killed while the job runs: the job fails, mpirun names the rank,
// and no output file (nor a temporary one) is left.
TEST_F(MpiCli, KilledRankLeavesNoOutput) {
  const fs::path out_dir = file("killed");
  fs::remove_all(out_dir);
  fs::create_directories(out_dir);
  const fs::path out = out_dir / "words.cnt";
  // Larger images: ~100k patches, whose k-means with no tolerance and a
  // high cap takes far longer than the second after which rank 1 (its
  // shell replaced by centrist, same pid) is killed.
  const fs::path big = file("big");
  if (!fs::exists(big)) testing::write_synthetic_dataset(big, 4, 8, 400, 480, 43);
  const std::string rank_command =
      "if [ \"$OMPI_COMM_WORLD_RANK\" = 1 ]; then (sleep 1; kill -9 $$) & fi; exec " +
      testing::centrist_command("", {"codebook -q --words 200 --sample 1 --tolerance 0 --max-iterations 100000 --threads 1",
                                     "--min-variance 0 --data", quote(big), "--out", quote(out)});
  std::string log;
  const int code = run_command(mpirun(2) + "sh -c '" + rank_command + "'", &log);
  EXPECT_NE(code, 0) << log;
  EXPECT_NE(log.find("rank 1"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out)) << log;
  EXPECT_FALSE(has_temporary_file(out_dir));
}

}  // namespace
}  // namespace centrist
