// Bad inputs through the CLI (and the API where it decides): every case checks
// the exit code and that the message names the file and the problem.
// Exit codes: 0 success, 1 error (nothing written), 3 some inputs skipped
// (named on stderr, the rest written), 105 an option out of range (CLI11).
#include <fstream>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "codebook/feature_file.hpp"
#include "core/centrist.hpp"
#include "core/dense_grid.hpp"
#include "core/image.hpp"
#include "support/test_support.hpp"
#include "tools/cli_test_util.hpp"

namespace centrist {
namespace {
namespace fs = std::filesystem;
using testing::run_command;
using testing::cli::centrist;
using testing::cli::quote;

// Copies a dataset folder (class folders of files).
void copy_dataset(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  fs::copy(from, to, fs::copy_options::recursive);
}

std::string png_bytes(const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  cv::imencode(".png", image, bytes);
  return {bytes.begin(), bytes.end()};
}

// One dataset, a codebook and a model trained on it, shared by the tests.
class BadInputCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("cli-bad-input");
    testing::write_synthetic_dataset(*dir_ / "data", 2, 4, 80, 96, 11);
    std::string output;
    ASSERT_EQ(run_command(centrist({"codebook -q --words 8 --data", quote(*dir_ / "data"), "--out",
                                    quote(*dir_ / "words.cnt")}),
                          &output),
              0)
        << output;
    ASSERT_EQ(run_command(centrist({"train -q --words 8 --data", quote(*dir_ / "data"), "--out",
                                    quote(*dir_ / "model.cnt")}),
                          &output),
              0)
        << output;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path data() { return *dir_ / "data"; }
  // A copy of the dataset under `name`, for tests that damage it.
  static fs::path dataset_copy(const std::string& name) {
    const fs::path d = *dir_ / name;
    fs::remove_all(d);
    copy_dataset(data(), d);
    return d;
  }
  static testing::ScratchDir* dir_;
};
testing::ScratchDir* BadInputCli::dir_ = nullptr;

// Expects `code` and an output naming every one of `words`.
#define EXPECT_RUN(command, expected_code, ...)                                                  \
  do {                                                                                           \
    std::string out_;                                                                            \
    const int code_ = run_command(command, &out_);                                               \
    EXPECT_EQ(code_, expected_code) << (command) << "\n" << out_;                                \
    for (const std::string& w_ : std::vector<std::string>{__VA_ARGS__})                          \
      EXPECT_NE(out_.find(w_), std::string::npos) << "'" << w_ << "' missing from: " << out_;    \
  } while (0)

struct BadImage {
  std::string file;     // file name, with an image extension
  std::string bytes;    // its content
  std::string problem;  // text the message must hold
};

std::vector<BadImage> bad_images() {
  const cv::Mat1b image = testing::synthetic_scene(2, 64, 64, 3);
  const std::string png = png_bytes(image);
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", image, jpeg);
  return {
      {"zero-bytes.jpg", "", "empty file (0 bytes)"},
      {"cut-header.jpg", std::string(jpeg.begin(), jpeg.begin() + 40), "not a decodable image"},
      {"cut-half.png", png.substr(0, png.size() / 2), "not a decodable image"},
      {"cut-half.jpg", std::string(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(jpeg.size() / 2)),
       "truncated JPEG"},
      {"notes.png", "these are notes, not pixels\n", "not a decodable image"},
      {"smaller-than-a-patch.png", png_bytes(testing::random_image(12, 15, 4)), "image is 15x12, smaller than the minimum 18x18"},
      {"one-row.png", png_bytes(testing::random_image(1, 300, 5)), "image is 300x1, smaller than the minimum"},
      {"one-column.png", png_bytes(testing::random_image(300, 1, 6)), "image is 1x300, smaller than the minimum"},
  };
}

TEST_F(BadInputCli, EveryCommandNamesABadImageAndItsProblem) {
  // All the bad files in one dataset (one run per command keeps this fast).
  const fs::path d = dataset_copy("bad-image");
  std::vector<std::string> names_and_problems;
  std::vector<std::string> files;
  for (const BadImage& bad : bad_images()) {
    testing::cli::write_bytes(d / "class1" / bad.file, bad.bytes);
    names_and_problems.push_back(bad.file + ": " + bad.problem);
    files.push_back(quote(d / "class1" / bad.file));
  }
  const fs::path out = *dir_ / "bad-image-out";
  fs::create_directories(out);
  const auto expect_every_file_named = [&](const std::string& command, int expected_code) {
    std::string output;
    EXPECT_EQ(run_command(command, &output), expected_code) << command << "\n" << output;
    for (const std::string& w : names_and_problems) EXPECT_NE(output.find(w), std::string::npos) << w << "\n" << output;
  };
  // describe and encode skip them (exit 3) and describe/encode the others.
  expect_every_file_named(centrist({"describe -q --data", quote(d)}), 3);
  expect_every_file_named(centrist({"encode -q --codebook", quote(*dir_ / "words.cnt"), "--data", quote(d), "--out",
                                    quote(out / "f.cfeat")}),
                          3);
  EXPECT_EQ(codebook::read_features(out / "f.cfeat").rows(), 8u);
  // train skips them, says so even with -q, and exits 3 with a whole model.
  expect_every_file_named(centrist({"train -q --words 8 --data", quote(d), "--out", quote(out / "m.cnt")}), 3);
  EXPECT_TRUE(fs::exists(out / "m.cnt"));
  // predict names each and exits 3.
  std::string predict = centrist({"predict -q --model", quote(*dir_ / "model.cnt")});
  for (const auto& f : files) predict += " " + f;
  expect_every_file_named(predict, 3);
  // codebook skips them as train does, and writes a whole codebook of the others.
  expect_every_file_named(centrist({"codebook -q --words 8 --data", quote(d), "--out", quote(out / "w.cnt")}), 3);
  EXPECT_TRUE(fs::exists(out / "w.cnt"));
  EXPECT_FALSE(testing::cli::has_temporary_file(out));
}

TEST_F(BadInputCli, GreyColourAlphaAndSixteenBitImagesGiveTheGreyDescriptors) {
  const fs::path d = *dir_ / "formats";
  fs::create_directories(d / "a");
  fs::create_directories(d / "b");
  const cv::Mat1b grey = testing::synthetic_scene(1, 72, 88, 21);
  cv::Mat colour, alpha, wide, wide_colour;
  cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
  cv::cvtColor(grey, alpha, cv::COLOR_GRAY2BGRA);
  grey.convertTo(wide, CV_16U, 257.0);
  cv::cvtColor(wide, wide_colour, cv::COLOR_GRAY2BGR);
  const std::vector<std::pair<std::string, cv::Mat>> variants = {
      {"1-grey.png", grey}, {"2-colour.png", colour}, {"3-alpha.png", alpha}, {"4-grey16.png", wide},
      {"5-colour16.png", wide_colour}, {"6-grey.tiff", grey}, {"7-colour.bmp", colour}};
  for (const auto& [name, image] : variants) ASSERT_TRUE(cv::imwrite((d / "a" / name).string(), image)) << name;
  cv::imwrite((d / "b" / "other.png").string(), testing::synthetic_scene(3, 72, 88, 22));

  // API: the dense descriptors of each file equal those of the 8-bit grey image.
  const core::DenseDescriptors expected = core::dense_centrist(grey);
  for (const auto& [name, image] : variants) {
    const core::DenseDescriptors got = core::dense_centrist(core::load_gray(d / "a" / name));
    ASSERT_EQ(got.count(), expected.count()) << name;
    EXPECT_EQ(got.histograms, expected.histograms) << name;
  }
  // CLI: every variant is accepted (exit 0) and encodes to the same row.
  EXPECT_RUN(centrist({"describe -q --data", quote(d)}), 0, "8 images");
  EXPECT_RUN(centrist({"encode -q --codebook", quote(*dir_ / "words.cnt"), "--data", quote(d), "--out",
                       quote(*dir_ / "formats.cfeat")}),
             0);
  const codebook::FeatureTable table = codebook::read_features(*dir_ / "formats.cfeat");
  ASSERT_EQ(table.rows(), 8u);
  // Rows are sorted by file name: the variants come first (class a), in order.
  for (std::size_t r = 1; r < variants.size(); ++r) {
    EXPECT_EQ(fs::path(table.paths[r]).filename(), variants[r].first);
    EXPECT_TRUE(table.features.row(static_cast<Eigen::Index>(r)) == table.features.row(0)) << variants[r].first;
  }
}

TEST_F(BadInputCli, EmptyClassFolderIsNamed) {
  const fs::path d = dataset_copy("empty-class");
  fs::create_directories(d / "forgotten");
  std::ofstream(d / "forgotten" / "readme.txt") << "no images here";
  const fs::path out = *dir_ / "empty-class-out";
  fs::create_directories(out);
  for (const std::string& command :
       {centrist({"describe -q --data", quote(d)}),
        centrist({"codebook -q --words 8 --data", quote(d), "--out", quote(out / "w.cnt")}),
        centrist({"encode -q --codebook", quote(*dir_ / "words.cnt"), "--data", quote(d), "--out", quote(out / "f.cfeat")}),
        centrist({"train -q --words 8 --data", quote(d), "--out", quote(out / "m.cnt")}),
        centrist({"experiment -q --configs bow-hik --splits 1 --train-per-class 2 --words 8 --data", quote(d), "--out",
                  quote(out / "x")})})
    EXPECT_RUN(command, 1, "forgotten", "no image");
  EXPECT_TRUE(fs::is_empty(out) || !fs::exists(out / "x" / "report.json"));
  EXPECT_FALSE(fs::exists(out / "w.cnt") || fs::exists(out / "f.cfeat") || fs::exists(out / "m.cnt"));
}

TEST_F(BadInputCli, OneClassIsAClearErrorWhereClassesAreNeeded) {
  const fs::path d = *dir_ / "one-class";
  testing::write_synthetic_dataset(d, 1, 4, 80, 96, 12);
  EXPECT_RUN(centrist({"train -q --words 8 --data", quote(d), "--out", quote(*dir_ / "one.cnt")}), 1, "class0",
             "only one class");
  EXPECT_RUN(centrist({"experiment -q --configs bow-hik --splits 1 --train-per-class 2 --words 8 --data", quote(d),
                       "--out", quote(*dir_ / "one-x")}),
             1, "one-class", "only one class");
  EXPECT_FALSE(fs::exists(*dir_ / "one.cnt"));
  EXPECT_FALSE(fs::exists(*dir_ / "one-x" / "report.json"));
  // A codebook does not need classes: one class is fine.
  EXPECT_RUN(centrist({"codebook -q --words 8 --data", quote(d), "--out", quote(*dir_ / "one-w.cnt")}), 0);
}

TEST_F(BadInputCli, FewerImagesThanTrainPerClassNamesTheClass) {
  // 4 images per class; a split needs at least one test image per class.
  for (const std::string& command :
       {centrist({"codebook -q --words 8 --train-per-class 4 --data", quote(data()), "--out", quote(*dir_ / "tpc.cnt")}),
        centrist({"train -q --words 8 --train-per-class 9 --data", quote(data()), "--out", quote(*dir_ / "tpc.cnt")}),
        centrist({"experiment -q --configs bow-hik --splits 1 --words 8 --train-per-class 4 --data", quote(data()),
                  "--out", quote(*dir_ / "tpc-x")})})
    EXPECT_RUN(command, 1, "class0", "4 images");
  EXPECT_FALSE(fs::exists(*dir_ / "tpc.cnt"));
  EXPECT_FALSE(fs::exists(*dir_ / "tpc-x" / "report.json"));
}

TEST_F(BadInputCli, UnreadableFolderAndFileAreNamed) {
  if (testing::cli::permissions_are_ignored(dir_->path()))
    GTEST_SKIP() << "running as root (or with CAP_DAC_OVERRIDE): chmod 000 does not stop reads here";
  const fs::path d = dataset_copy("unreadable");
  fs::permissions(d / "class1", fs::perms::none);
  EXPECT_RUN(centrist({"describe -q --data", quote(d)}), 1, "class1", "ermission denied");
  EXPECT_RUN(centrist({"codebook -q --words 8 --data", quote(d), "--out", quote(*dir_ / "u.cnt")}), 1, "class1",
             "ermission denied");
  EXPECT_RUN(centrist({"train -q --words 8 --data", quote(d), "--out", quote(*dir_ / "u.cnt")}), 1, "class1",
             "ermission denied");
  fs::permissions(d / "class1", fs::perms::owner_all);
  // An unreadable image: skipped by describe, fatal for codebook.
  fs::path image;
  for (const auto& e : fs::directory_iterator(d / "class1")) image = e.path();
  fs::permissions(image, fs::perms::none);
  EXPECT_RUN(centrist({"describe -q --data", quote(d)}), 3, image.filename().string(), "cannot open");
  EXPECT_RUN(centrist({"codebook -q --words 8 --data", quote(d), "--out", quote(*dir_ / "u.cnt")}), 1,
             image.filename().string(), "cannot open");
  fs::permissions(image, fs::perms::owner_all);
  EXPECT_FALSE(fs::exists(*dir_ / "u.cnt"));
}

TEST_F(BadInputCli, CodebookLargerThanThePatchesIsAClearError) {
  EXPECT_RUN(centrist({"codebook -q --words 90000 --data", quote(data()), "--out", quote(*dir_ / "big.cnt")}), 1,
             "90000", "fewer than");
  EXPECT_RUN(centrist({"train -q --words 90000 --data", quote(data()), "--out", quote(*dir_ / "big.cnt")}), 1,
             "90000", "fewer than");
  EXPECT_FALSE(fs::exists(*dir_ / "big.cnt"));
}

TEST_F(BadInputCli, OptionsOutOfRangeNameTheOption) {
  const std::string d = "--data " + quote(data());
  const std::string o = "--out " + quote(*dir_ / "range.out");
  const std::string cb = "--codebook " + quote(*dir_ / "words.cnt");
  struct Case {
    std::string args;
    std::string option;
  };
  const std::vector<Case> cases = {
      {"codebook " + d + " " + o + " --words 0", "--words"},
      {"codebook " + d + " " + o + " --sample 1.5", "--sample"},
      {"codebook " + d + " " + o + " --kernel cosine", "--kernel"},
      {"codebook " + d + " " + o + " --patch 1", "--patch"},
      {"describe " + d + " --format yaml", "--format"},
      {"encode " + cb + " " + d + " " + o + " --levels 7", "--levels"},
      {"train " + d + " " + o + " --words 1", "--words"},
      {"train " + d + " " + o + " --classifier forest", "--classifier"},
      {"predict --model " + quote(*dir_ / "model.cnt") + " --top 0 " + quote(data()), "--top"},
      {"experiment " + d + " " + o + " --splits 0", "--splits"},
      {"train " + d + " " + o + " --words many", "--words"},
  };
  // Usage errors exit with status 2, as Unix tools do, naming the command and the option.
  for (const Case& c : cases) EXPECT_RUN(centrist({c.args}), 2, c.option);
  EXPECT_FALSE(fs::exists(*dir_ / "range.out"));
  // Unknown options and missing required ones are usage errors too.
  EXPECT_RUN(centrist({"train", d, o, "--no-such-option"}), 2, "centrist train: unknown option --no-such-option");
  EXPECT_RUN(centrist({"train", d}), 2, "--out");
  // A misspelt required option is named as unknown, not as missing.
  EXPECT_RUN(centrist({"predict", "--mdoel", "x.cnt", d}), 2, "centrist predict: unknown option --mdoel");
  EXPECT_RUN(centrist({"train", d, o, "stray"}), 2, "unexpected argument stray");
  // No command, or an unknown one: the list of commands.
  EXPECT_RUN(centrist({"frobnicate"}), 2, "unknown command 'frobnicate'");
  EXPECT_RUN(testing::centrist_command("", {}), 2, "experiment");
}

}  // namespace
}  // namespace centrist
