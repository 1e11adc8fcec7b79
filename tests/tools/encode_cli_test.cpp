// `centrist encode` end to end on a generated dataset.
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "codebook/bow_encoder.hpp"
#include "codebook/bow_test_util.hpp"
#include "codebook/feature_file.hpp"
#include "core/dataset.hpp"
#include "core/image.hpp"
#include "support/test_support.hpp"

namespace centrist {
namespace {
namespace fs = std::filesystem;
using centrist::testing::run_command;

using centrist::testing::quote;

// `centrist encode` with the given arguments.
std::string encode_cmd(std::initializer_list<std::string> args) { return centrist::testing::centrist_command("encode", args); }

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A dataset and a small codebook of its patches, saved.
struct Fixture {
  explicit Fixture(const std::string& name) : dir(name) {
    centrist::testing::write_synthetic_dataset(dir / "data", 3, 4, 80, 96);
    data = core::scan_dataset(dir / "data");
    std::vector<core::DenseDescriptors> d;
    for (const auto& im : data.images) d.push_back(core::dense_centrist(core::load_gray(im.path)));
    book = codebook::testing::hik_codebook(d, 10, codebook::PatchParams{}, 4);
    book.save(dir / "words.cnt");
  }
  centrist::testing::ScratchDir dir;
  core::Dataset data;
  codebook::Codebook book;
};

TEST(EncodeCli, WritesTheFeaturesOfEveryImage) {
  Fixture f("cli-encode");
  std::string output;
  ASSERT_EQ(run_command(encode_cmd({"--codebook", quote(f.dir / "words.cnt"), "--data", quote(f.dir / "data"), "--out",
                                    quote(f.dir / "f.cfeat"), "--threads 2"}),
                        &output),
            0)
      << output;
  EXPECT_NE(output.find("encoded 12 images"), std::string::npos) << output;
  const codebook::FeatureTable t = codebook::read_features(f.dir / "f.cfeat");
  ASSERT_EQ(t.rows(), 12u);
  ASSERT_EQ(t.dims(), 10u * 31u);
  EXPECT_EQ(t.class_names, f.data.class_names);
  EXPECT_EQ(t.meta("encoder"), "bow");
  EXPECT_EQ(t.meta("words"), "10");
  EXPECT_EQ(t.meta("normalization"), "level");
  const codebook::BowEncoder encoder(f.book);
  for (std::size_t i = 0; i < t.rows(); ++i) {
    EXPECT_EQ(t.paths[i], f.data.images[i].path.string());
    EXPECT_EQ(t.labels[i], f.data.images[i].label);
    const std::vector<float> v = encoder.encode_image(core::load_gray(f.data.images[i].path));
    ASSERT_TRUE(std::equal(v.begin(), v.end(), t.features.row(static_cast<Eigen::Index>(i)).data())) << i;
  }
}

TEST(EncodeCli, CsvAndNpyHoldTheSameTableAndTheCacheChangesNothing) {
  Fixture f("cli-encode-formats");
  const std::string common = "-q --codebook " + quote(f.dir / "words.cnt") + " --data " + quote(f.dir / "data") +
                             " --normalization block --weighting power2 --levels 1";
  ASSERT_EQ(run_command(encode_cmd({common, "--out", quote(f.dir / "a.cfeat")})), 0);
  ASSERT_EQ(run_command(encode_cmd({common, "--out", quote(f.dir / "b.csv")})), 0);
  ASSERT_EQ(run_command(encode_cmd({common, "--out", quote(f.dir / "c.npy")})), 0);
  ASSERT_EQ(run_command(encode_cmd({common, "--format csv", "--out", quote(f.dir / "d.txt")})), 0);
  ASSERT_TRUE(fs::exists(f.dir / "c.labels.csv"));
  const auto a = codebook::read_features(f.dir / "a.cfeat");
  EXPECT_EQ(a.dims(), 10u * 6u);
  for (const char* other : {"b.csv", "c.npy", "d.txt"}) {
    const auto b = codebook::read_features(f.dir / other);
    EXPECT_TRUE(b.features == a.features) << other;
    EXPECT_EQ(b.labels, a.labels) << other;
    EXPECT_EQ(b.paths, a.paths) << other;
  }
  // With a descriptor cache: the first run fills it, the second reads it;
  // both write the same bytes as the run without it.
  for (int run = 0; run < 2; ++run) {
    ASSERT_EQ(run_command(encode_cmd({common, "--cache", quote(f.dir / "cache"), "--out", quote(f.dir / "e.cfeat")})), 0);
    EXPECT_EQ(slurp(f.dir / "e.cfeat"), slurp(f.dir / "a.cfeat")) << run;
  }
  EXPECT_FALSE(fs::is_empty(f.dir / "cache"));
}

TEST(EncodeCli, BadInputsGiveAClearErrorNamingTheFile) {
  Fixture f("cli-encode-bad");
  std::string output;
  // Missing codebook.
  EXPECT_EQ(run_command(encode_cmd({"--codebook", quote(f.dir / "nope.cnt"), "--data", quote(f.dir / "data"), "--out",
                                    quote(f.dir / "x.cfeat")}),
                        &output),
            1);
  EXPECT_NE(output.find("nope.cnt"), std::string::npos) << output;
  // A file that is not a codebook.
  std::ofstream(f.dir / "junk.cnt") << "definitely not a codebook";
  EXPECT_EQ(run_command(encode_cmd({"--codebook", quote(f.dir / "junk.cnt"), "--data", quote(f.dir / "data"), "--out",
                                    quote(f.dir / "x.cfeat")}),
                        &output),
            1);
  EXPECT_NE(output.find("junk.cnt"), std::string::npos) << output;
  // Missing dataset folder.
  EXPECT_EQ(run_command(encode_cmd({"--codebook", quote(f.dir / "words.cnt"), "--data", quote(f.dir / "missing"),
                                    "--out", quote(f.dir / "x.cfeat")}),
                        &output),
            1);
  EXPECT_NE(output.find("missing"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(f.dir / "x.cfeat"));
  // Output folder that does not exist.
  EXPECT_EQ(run_command(encode_cmd({"--codebook", quote(f.dir / "words.cnt"), "--data", quote(f.dir / "data"), "--out",
                                    quote(f.dir / "no" / "x.cfeat")}),
                        &output),
            1);
  EXPECT_NE(output.find("x.cfeat"), std::string::npos) << output;
  // A broken image: named, skipped (exit 3), the others are written.
  std::ofstream(f.dir / "data" / "class1" / "broken.png") << "not a png";
  EXPECT_EQ(run_command(encode_cmd({"--codebook", quote(f.dir / "words.cnt"), "--data", quote(f.dir / "data"), "--out",
                                    quote(f.dir / "y.cfeat")}),
                        &output),
            3);
  EXPECT_NE(output.find("broken.png"), std::string::npos) << output;
  EXPECT_EQ(codebook::read_features(f.dir / "y.cfeat").rows(), 12u);
  // Usage errors: missing --out.
  EXPECT_NE(run_command(encode_cmd({"--codebook", quote(f.dir / "words.cnt")}), &output), 0);
  EXPECT_NE(output.find("--out"), std::string::npos) << output;
}

}  // namespace
}  // namespace centrist
