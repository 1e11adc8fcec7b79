// Bounded memory through the CLI: --memory-limit sizes the batches without
// changing any output, and a limit that cannot fit is a clear error before
// any work (no output written).
#include <gtest/gtest.h>

#include "codebook/bow_test_util.hpp"
#include "core/dataset.hpp"
#include "core/image.hpp"
#include "support/test_support.hpp"
#include "tools/cli_test_util.hpp"

namespace centrist {
namespace {
namespace fs = std::filesystem;
using centrist::testing::centrist_command;
using centrist::testing::quote;
using centrist::testing::run_command;
using centrist::testing::cli::slurp;

// Everything but the last line (the timing).
std::string without_timing(const std::string& out) {
  const std::size_t end = out.find_last_of('\n', out.size() >= 2 ? out.size() - 2 : 0);
  return out.substr(0, end);
}

struct Data {
  explicit Data(const std::string& name) : dir(name) {
    centrist::testing::write_synthetic_dataset(dir / "data", 3, 4, 80, 96);
    const core::Dataset data = core::scan_dataset(dir / "data");
    std::vector<core::DenseDescriptors> d;
    for (const auto& im : data.images) d.push_back(core::dense_centrist(core::load_gray(im.path)));
    codebook::testing::hik_codebook(d, 10, codebook::PatchParams{}, 4).save(dir / "words.cnt");
  }
  centrist::testing::ScratchDir dir;
};

TEST(StreamingCli, EncodeInSmallBatchesWritesTheSameBytes) {
  Data f("cli-stream-encode");
  for (const char* ext : {"cfeat", "csv"}) {
    const fs::path whole = f.dir / (std::string("whole.") + ext), batched = f.dir / (std::string("batched.") + ext);
    const std::string common = "--codebook " + quote(f.dir / "words.cnt") + " --data " + quote(f.dir / "data");
    std::string output;
    ASSERT_EQ(run_command(centrist_command("encode", {common, "--out", quote(whole)}), &output), 0) << output;
    // The 64 MiB base plus room for one image per batch (the estimate assumes 256 px images).
    ASSERT_EQ(run_command(centrist_command("encode", {common, "--out", quote(batched), "--memory-limit 65M"}), &output), 0)
        << output;
    EXPECT_NE(output.find("encoded 12 images"), std::string::npos) << output;
    EXPECT_EQ(slurp(whole), slurp(batched)) << ext;
  }
}

TEST(StreamingCli, DescribeInSmallBatchesPrintsTheSameStatistics) {
  Data f("cli-stream-describe");
  std::string whole, batched;
  ASSERT_EQ(run_command(centrist_command("describe", {"-q", "--data", quote(f.dir / "data")}), &whole), 0) << whole;
  ASSERT_EQ(run_command(centrist_command("describe", {"-q", "--data", quote(f.dir / "data"), "--memory-limit 64.5M"}), &batched), 0)
      << batched;
  EXPECT_NE(whole.find("12 images"), std::string::npos) << whole;
  EXPECT_EQ(without_timing(whole), without_timing(batched));
}

TEST(StreamingCli, TooSmallMemoryLimitIsAClearErrorBeforeWork) {
  Data f("cli-stream-limit");
  const std::string data = "--data " + quote(f.dir / "data");
  struct Case {
    std::string command, needs;
  } cases[] = {
      {centrist_command("train", {data, "--out", quote(f.dir / "m.cnt"), "--words 10", "--memory-limit 64M"}),
       "train needs about"},
      {centrist_command("experiment", {data, "--out", quote(f.dir / "exp"), "--configs bow-hik", "--splits 1",
                                       "--train-per-class 2", "--words 10", "--memory-limit 64M"}),
       "experiment needs about"},
      {centrist_command("encode", {"--codebook", quote(f.dir / "words.cnt"), data, "--out", quote(f.dir / "f.cfeat"),
                                   "--memory-limit 64M"}),
       "encode needs about"},
      {centrist_command("describe", {data, "--memory-limit 1M"}), "describe needs about"},
  };
  for (const Case& c : cases) {
    std::string output;
    EXPECT_EQ(run_command(c.command, &output), 1) << c.command << "\n" << output;
    EXPECT_NE(output.find(c.needs), std::string::npos) << output;
    EXPECT_NE(output.find("the memory limit is"), std::string::npos) << output;
    EXPECT_NE(output.find("raise --memory-limit"), std::string::npos) << output;
    EXPECT_EQ(output.find("images:"), std::string::npos) << "work started: " << output;
  }
  EXPECT_FALSE(fs::exists(f.dir / "m.cnt"));
  EXPECT_FALSE(fs::exists(f.dir / "f.cfeat"));
  EXPECT_FALSE(fs::exists(f.dir / "exp" / "report.json"));
  // A malformed size is a usage error.
  std::string output;
  EXPECT_EQ(run_command(centrist_command("train", {data, "--out", quote(f.dir / "m.cnt"), "--memory-limit 12Q"}), &output),
            2)
      << output;
  EXPECT_NE(output.find("12Q"), std::string::npos) << output;
}

}  // namespace
}  // namespace centrist
