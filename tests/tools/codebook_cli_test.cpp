#include <fstream>

#include <gtest/gtest.h>

#include "codebook/codebook.hpp"
#include "support/test_support.hpp"

namespace centrist {
namespace {
namespace fs = std::filesystem;
using testing::run_command;

using centrist::testing::quote;

// `centrist codebook` with the given arguments.
std::string codebook_cmd(std::initializer_list<std::string> args) { return centrist::testing::centrist_command("codebook", args); }

TEST(CodebookCli, WritesALoadableCodebook) {
  testing::ScratchDir dir("cli-codebook");
  testing::write_synthetic_dataset(dir / "data", 3, 4);
  for (const char* kernel : {"euclidean", "hik"}) {
    const fs::path out = dir / (std::string("words-") + kernel + ".cnt");
    std::string output;
    const int code = run_command(codebook_cmd({"--data", quote(dir / "data"), "--out", quote(out), "--words 12",
                                               "--kernel", kernel, "--seed 5 --threads 2"}),
                                 &output);
    ASSERT_EQ(code, 0) << output;
    EXPECT_NE(output.find("iteration"), std::string::npos) << output;  // per-iteration progress
    const codebook::Codebook cb = codebook::Codebook::load(out);
    EXPECT_EQ(cb.size(), 12);
    EXPECT_EQ(to_string(cb.kernel()), kernel);
    EXPECT_GT(cb.training_info().patches, 12u);
  }
}

TEST(CodebookCli, SameSeedSameBytesWhateverTheThreads) {
  testing::ScratchDir dir("cli-codebook-threads");
  testing::write_synthetic_dataset(dir / "data", 2, 4);
  std::string files[2];
  for (int t = 1; t <= 2; ++t) {
    const fs::path out = dir / (t == 1 ? "w1.cnt" : "w2.cnt");
    ASSERT_EQ(run_command(codebook_cmd({"-q --data", quote(dir / "data"), "--out", quote(out),
                                        "--words 8 --seed 9 --train-per-class 2 --threads", std::to_string(t)})),
              0);
    std::ifstream in(out, std::ios::binary);
    files[t - 1].assign(std::istreambuf_iterator<char>(in), {});
  }
  EXPECT_FALSE(files[0].empty());
  EXPECT_EQ(files[0], files[1]);
}

TEST(CodebookCli, BadDataFolderFailsNamingIt) {
  testing::ScratchDir dir("cli-codebook-bad");
  const fs::path missing = dir / "no-such-folder";
  std::string output;
  const int code = run_command(codebook_cmd({"--data", quote(missing), "--out", quote(dir / "x.cnt")}), &output);
  EXPECT_EQ(code, 1) << output;
  EXPECT_NE(output.find("no-such-folder"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(dir / "x.cnt"));
}

TEST(CodebookCli, UnreadableImageFailsNamingIt) {
  testing::ScratchDir dir("cli-codebook-broken");
  testing::write_synthetic_dataset(dir / "data", 2, 2);
  fs::path broken;
  for (const auto& e : fs::directory_iterator(dir / "data")) {
    broken = e.path() / "broken.png";
    break;
  }
  {
    std::ofstream out(broken, std::ios::binary);
    out << "not an image";
  }
  std::string output;
  const int code =
      run_command(codebook_cmd({"-q --data", quote(dir / "data"), "--out", quote(dir / "x.cnt"), "--words 4"}), &output);
  // As train does: the image is skipped, named even with -q, exit status 3, a whole codebook.
  EXPECT_EQ(code, 3) << output;
  EXPECT_NE(output.find("broken.png"), std::string::npos) << output;
  EXPECT_NE(output.find("not a decodable image"), std::string::npos) << output;
  EXPECT_TRUE(fs::exists(dir / "x.cnt"));
}

TEST(CodebookCli, HelpDocumentsEveryOption) {
  std::string output;
  ASSERT_EQ(run_command(codebook_cmd({"--help"}), &output), 0);
  for (const char* option : {"--data", "--out", "--words", "--kernel", "--sample", "--seed", "--threads",
                             "--train-per-class", "--normalization", "--min-variance"})
    EXPECT_NE(output.find(option), std::string::npos) << option;
}

TEST(CodebookCli, TooFewPatchesIsAClearError) {
  testing::ScratchDir dir("cli-codebook-few");
  testing::write_synthetic_dataset(dir / "data", 2, 1, 40, 40);
  std::string output;
  const int code =
      run_command(codebook_cmd({"-q --data", quote(dir / "data"), "--out", quote(dir / "x.cnt"), "--words 5000"}), &output);
  EXPECT_EQ(code, 1) << output;
  EXPECT_NE(output.find("fewer than"), std::string::npos) << output;
}

}  // namespace
}  // namespace centrist
