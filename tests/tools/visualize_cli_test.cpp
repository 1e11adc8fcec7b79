// `centrist visualize` end to end: codeword maps, sheets, CT images.
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "codebook/bow_test_util.hpp"
#include "codebook/codeword_map.hpp"
#include "codebook/codeword_map_render.hpp"
#include "core/census_transform.hpp"
#include "core/image.hpp"
#include "support/test_support.hpp"

namespace centrist {
namespace {
namespace fs = std::filesystem;
using centrist::testing::run_command;

using centrist::testing::quote;

// `centrist visualize` with the given arguments.
std::string visualize_cmd(std::initializer_list<std::string> args) { return centrist::testing::centrist_command("visualize", args); }

struct Fixture {
  explicit Fixture(const std::string& name) : dir(name) {
    fs::create_directories(dir / "in" / "other");
    for (int k = 0; k < 3; ++k) {
      const cv::Mat1b img = centrist::testing::synthetic_scene(k, 70 + 9 * k, 90, 30 + k);
      cv::imwrite((dir / "in" / ("scene" + std::to_string(k) + ".png")).string(), img);
    }
    cv::imwrite((dir / "in" / "other" / "scene0.png").string(), centrist::testing::synthetic_scene(4, 64, 64, 3));
    book = codebook::testing::euclidean_codebook(codebook::testing::sample_descriptors(4, 80, 80, 2), 16,
                                                 codebook::PatchParams{}, 7);
    book.save(dir / "words.cnt");
  }
  centrist::testing::ScratchDir dir;
  codebook::Codebook book;
};

TEST(VisualizeCli, DrawsTheCodewordMapSheetAndCensusImage) {
  Fixture f("cli-visualize");
  std::string output;
  ASSERT_EQ(run_command(visualize_cmd({"--codebook", quote(f.dir / "words.cnt"), quote(f.dir / "in" / "scene1.png"),
                                       quote(f.dir / "in" / "scene2.png"), "--out", quote(f.dir / "out"), "--ct"}),
                        &output),
            0)
      << output;
  for (const char* stem : {"scene1", "scene2"}) {
    const cv::Mat1b gray = core::load_gray(f.dir / "in" / (std::string(stem) + ".png"));
    const cv::Mat3b map = cv::imread((f.dir / "out" / (std::string(stem) + "-codewords.png")).string(), cv::IMREAD_COLOR);
    const cv::Mat3b sheet = cv::imread((f.dir / "out" / (std::string(stem) + "-sheet.png")).string(), cv::IMREAD_COLOR);
    const cv::Mat1b ct = cv::imread((f.dir / "out" / (std::string(stem) + "-ct.png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(map.size(), gray.size()) << stem;
    ASSERT_FALSE(sheet.empty());
    EXPECT_GT(sheet.cols, 3 * gray.cols);  // three panels side by side
    EXPECT_GT(sheet.rows, gray.rows);
    ASSERT_EQ(ct.size(), cv::Size(gray.cols - 2, gray.rows - 2));
    EXPECT_EQ(cv::countNonZero(ct != core::census_transform(gray)), 0);
    // The pixels carry the fixed colour of the brute-force codeword.
    const cv::Mat1b ct_ref = core::census_transform(gray);
    for (int y = 0; y < gray.rows; y += 7) {
      for (int x = 0; x < gray.cols; x += 5) {
        const int w = codebook::codeword_at(f.book, gray, ct_ref, {x, y});
        const cv::Vec3b expected = w >= 0                      ? codebook::codeword_colour(w)
                                   : w == codebook::kMapOutside ? codebook::outside_colour()
                                                                : codebook::excluded_colour();
        ASSERT_EQ(map(y, x), expected) << stem << " at " << x << "," << y;
      }
    }
  }
  EXPECT_NE(output.find("scene1-sheet.png"), std::string::npos) << output;
}

TEST(VisualizeCli, SameNamesDoNotOverwriteEachOther) {
  Fixture f("cli-visualize-names");
  ASSERT_EQ(run_command(visualize_cmd({"-q --codebook", quote(f.dir / "words.cnt"), quote(f.dir / "in" / "scene0.png"),
                                       quote(f.dir / "in" / "other" / "scene0.png"), "--out", quote(f.dir / "out")})),
            0);
  EXPECT_EQ(cv::imread((f.dir / "out" / "scene0-codewords.png").string()).size(), cv::Size(90, 70));
  EXPECT_EQ(cv::imread((f.dir / "out" / "scene0-2-codewords.png").string()).size(), cv::Size(64, 64));
  EXPECT_FALSE(fs::exists(f.dir / "out" / "scene0-ct.png"));  // only with --ct
}

TEST(VisualizeCli, BadInputsGiveAClearErrorNamingTheFile) {
  Fixture f("cli-visualize-bad");
  std::ofstream(f.dir / "in" / "broken.png") << "not an image";
  std::string output;
  // A broken image: named, exit 1; the good one is still drawn.
  EXPECT_EQ(run_command(visualize_cmd({"--codebook", quote(f.dir / "words.cnt"), quote(f.dir / "in" / "broken.png"),
                                       quote(f.dir / "in" / "scene0.png"), "--out", quote(f.dir / "out")}),
                        &output),
            1);
  EXPECT_NE(output.find("broken.png"), std::string::npos) << output;
  EXPECT_TRUE(fs::exists(f.dir / "out" / "scene0-sheet.png"));
  EXPECT_FALSE(fs::exists(f.dir / "out" / "broken-sheet.png"));
  // Missing codebook.
  EXPECT_EQ(run_command(visualize_cmd({"--codebook", quote(f.dir / "none.cnt"), quote(f.dir / "in" / "scene0.png"),
                                       "--out", quote(f.dir / "out2")}),
                        &output),
            1);
  EXPECT_NE(output.find("none.cnt"), std::string::npos) << output;
  // --out is a file.
  EXPECT_EQ(run_command(visualize_cmd({"--codebook", quote(f.dir / "words.cnt"), quote(f.dir / "in" / "scene0.png"),
                                       "--out", quote(f.dir / "words.cnt")}),
                        &output),
            1);
  EXPECT_NE(output.find("words.cnt"), std::string::npos) << output;
}

}  // namespace
}  // namespace centrist
