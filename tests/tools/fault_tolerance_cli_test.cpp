// Fault tolerance through the CLI: `codebook`, `encode`, `train` and
// `experiment` interrupted half-way (SIGINT and SIGTERM, sent when a given
// progress line appears) and writing into a read-only or full output
// location. Every output file must be complete or absent, a previous file
// must stay as it was, and no temporary file may be left behind.
// (TrainCli.InterruptLeavesNoPartialModel times SIGINT on `train`; these
// tests synchronise on the progress output instead and cover the others.)
#include <signal.h>

#include <fstream>
#include <vector>

#include <gtest/gtest.h>

#include "classifiers/pipeline/model.hpp"
#include "codebook/codebook.hpp"
#include "codebook/feature_file.hpp"
#include "support/test_support.hpp"
#include "tools/cli_test_util.hpp"

namespace centrist {
namespace {
namespace fs = std::filesystem;
using testing::cli::ChildOptions;
using testing::cli::ChildResult;
using testing::cli::has_temporary_file;
using testing::cli::run_child;
using testing::cli::slurp;

class FaultCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("cli-faults");
    testing::write_synthetic_dataset(*dir_ / "data", 4, 10, 160, 192, 31);
    const ChildResult r = run_child({"codebook", "-q", "--words", "16", "--data", data().string(), "--out",
                                     (*dir_ / "words.cnt").string()});
    ASSERT_EQ(r.code, 0) << r.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path data() { return *dir_ / "data"; }
  static fs::path words() { return *dir_ / "words.cnt"; }
  static fs::path fresh_dir(const std::string& name) {
    const fs::path d = *dir_ / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }
  static testing::ScratchDir* dir_;
};
testing::ScratchDir* FaultCli::dir_ = nullptr;

struct Job {
  std::string name;
  std::vector<std::string> args;  // without --out
  std::string out_flag;           // "--out"
  bool out_is_folder = false;     // experiment writes a folder of reports
};

std::vector<Job> jobs(const fs::path& data, const fs::path& words) {
  return {
      {"codebook", {"codebook", "--words", "32", "--data", data.string()}, "--out"},
      {"encode", {"encode", "--codebook", words.string(), "--data", data.string()}, "--out"},
      {"train", {"train", "--words", "16", "--data", data.string()}, "--out"},
      {"experiment",
       {"experiment", "--configs", "bow-hik", "--splits", "2", "--train-per-class", "5", "--words", "16", "--data",
        data.string()},
       "--out",
       true},
  };
}

fs::path output_of(const Job& job, const fs::path& dir) {
  if (job.out_is_folder) return dir / "reports";
  return dir / (job.name == "encode" ? "out.cfeat" : "out.cnt");
}

// Whether the file a job wrote is whole: it loads.
void expect_complete(const Job& job, const fs::path& out) {
  if (job.name == "codebook") {
    EXPECT_NO_THROW((void)codebook::Codebook::load(out));
  }
  if (job.name == "encode") {
    EXPECT_NO_THROW((void)codebook::read_features(out));
  }
  if (job.name == "train") {
    EXPECT_NO_THROW((void)Model::load(out));
  }
}

// Progress lines after which each job still has work left (a later task
// begins, or every image is still to do, so the interrupt is certain to be
// seen). encode is one task, "encoding images", describing and encoding a
// batch at a time: both signals come at its start.
std::vector<std::string> early_markers(const std::string& job) {
  if (job == "codebook") return {"describing images: started", "k-means++ seeding: started"};
  if (job == "encode") return {"encoding images: started", "encoding images: started"};
  if (job == "train") return {"loading images: started", "k-means++ seeding: started", "encoding images: started"};
  return {"loading images: started", "k-means++ seeding: started", "binary SVMs: started"};
}

TEST_F(FaultCli, InterruptHalfWayLeavesThePreviousFileOrNothing) {
  for (const Job& job : jobs(data(), words())) {
    int case_number = 0;
    // Signals alternate over the markers: every job gets both.
    for (const std::string& marker : early_markers(job.name)) {
      {
        const int sig = case_number % 2 == 0 ? SIGINT : SIGTERM;
        SCOPED_TRACE(job.name + " interrupted by " + (sig == SIGINT ? "SIGINT" : "SIGTERM") + " after '" + marker + "'");
        const fs::path dir = fresh_dir("interrupt-" + job.name + "-" + std::to_string(case_number));
        const fs::path out = output_of(job, dir);
        // Half of the runs overwrite a previous output, which must survive.
        const bool previous = case_number % 2 == 0;
        if (previous && !job.out_is_folder) testing::cli::write_bytes(out, "previous output\n");
        std::vector<std::string> args = job.args;
        args.push_back(job.out_flag);
        args.push_back(out.string());
        ChildOptions options;
        options.signal_after = marker;
        options.signal = sig;
        const ChildResult r = run_child(args, options);
        ASSERT_TRUE(r.signalled) << "progress line never printed:\n" << r.output;
        EXPECT_EQ(r.code, 130) << r.output;
        EXPECT_NE(r.output.find("interrupted; no partial output was written"), std::string::npos) << r.output;
        if (job.out_is_folder) {
          for (const char* f : {"report.json", "report.md", "confusion.png", "confusion.csv"})
            EXPECT_FALSE(fs::exists(out / f)) << f;
        } else if (previous) {
          EXPECT_EQ(slurp(out), "previous output\n");
        } else {
          EXPECT_FALSE(fs::exists(out));
        }
        EXPECT_FALSE(has_temporary_file(dir));
      }
      ++case_number;
    }
  }
}

TEST_F(FaultCli, InterruptNearTheEndGivesAWholeFileOrNone) {
  // Late in the run (after the last k-means iteration line, or while the SVMs
  // train) the job may finish before it sees the signal: then the file must
  // load; otherwise there is none.
  for (const Job& job : jobs(data(), words())) {
    if (job.out_is_folder) continue;
    for (const int sig : {SIGINT, SIGTERM}) {
      SCOPED_TRACE(job.name + (sig == SIGINT ? " SIGINT" : " SIGTERM"));
      const fs::path dir = fresh_dir("late-" + job.name + std::to_string(sig));
      const fs::path out = output_of(job, dir);
      std::vector<std::string> args = job.args;
      args.push_back(job.out_flag);
      args.push_back(out.string());
      ChildOptions options;
      options.signal_after = job.name == "encode" ? "encoding images: started" : job.name == "train" ? "binary SVMs: started" : "iteration";
      options.signal = sig;
      options.delay = std::chrono::milliseconds(20);
      const ChildResult r = run_child(args, options);
      ASSERT_TRUE(r.signalled) << r.output;
      if (r.code == 130) {
        EXPECT_FALSE(fs::exists(out));
      } else {
        EXPECT_EQ(r.code, 0) << r.output;
        expect_complete(job, out);
      }
      EXPECT_FALSE(has_temporary_file(dir));
    }
  }
}

TEST_F(FaultCli, FullDiskFailsCleanlyAndKeepsThePreviousFile) {
  // RLIMIT_FSIZE of 1 KiB in the child, SIGXFSZ ignored: every write past
  // 1 KiB fails with EFBIG, as on a full disk. Each output is larger.
  for (const Job& job : jobs(data(), words())) {
    SCOPED_TRACE(job.name);
    const fs::path dir = fresh_dir("full-" + job.name);
    const fs::path out = output_of(job, dir);
    const fs::path previous_file = job.out_is_folder ? out / "report.json" : out;
    fs::create_directories(previous_file.parent_path());
    testing::cli::write_bytes(previous_file, "previous output\n");
    std::vector<std::string> args = job.args;
    args.push_back("-q");
    args.push_back(job.out_flag);
    args.push_back(out.string());
    ChildOptions options;
    options.file_size_limit = 1024;
    const ChildResult r = run_child(args, options);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find(previous_file.string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("write failed"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;
    EXPECT_EQ(slurp(previous_file), "previous output\n");
    EXPECT_FALSE(has_temporary_file(dir));
    if (job.out_is_folder) {
      for (const char* f : {"report.md", "confusion.png", "confusion.csv"}) EXPECT_FALSE(fs::exists(out / f)) << f;
    }
  }
}

TEST_F(FaultCli, ReadOnlyOutputFolderFailsCleanly) {
  if (testing::cli::permissions_are_ignored(dir_->path()))
    GTEST_SKIP() << "running as root (or with CAP_DAC_OVERRIDE): a read-only folder is still writable here";
  for (const Job& job : jobs(data(), words())) {
    SCOPED_TRACE(job.name);
    const fs::path dir = fresh_dir("read-only-" + job.name);
    const fs::path out = output_of(job, dir);
    if (job.out_is_folder) fs::create_directories(out);
    const fs::path locked = job.out_is_folder ? out : dir;
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    std::vector<std::string> args = job.args;
    args.push_back("-q");
    args.push_back(job.out_flag);
    args.push_back(out.string());
    const ChildResult r = run_child(args);
    fs::permissions(locked, fs::perms::owner_all);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find(out.string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("ermission denied"), std::string::npos) << r.output;
    EXPECT_FALSE(has_temporary_file(dir));
  }
}

}  // namespace
}  // namespace centrist
