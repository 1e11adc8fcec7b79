#include "core/image.hpp"

#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.hpp"
#include "core/image_input.hpp"
#include "support/test_support.hpp"

namespace centrist::core {
namespace {
namespace fs = std::filesystem;

std::string error_of(const fs::path& p) {
  try {
    read_image(p, ImageParams{});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Image, LoadsGrayColourAlphaAnd16Bit) {
  testing::ScratchDir dir("image-formats");
  const cv::Mat1b gray = testing::random_image(30, 40, 1);
  cv::imwrite((dir / "g.png").string(), gray);
  cv::Mat colour;
  cv::merge(std::vector<cv::Mat>{gray, gray, gray}, colour);
  cv::imwrite((dir / "c.png").string(), colour);
  cv::Mat alpha;
  cv::merge(std::vector<cv::Mat>{gray, gray, gray, gray}, alpha);
  cv::imwrite((dir / "a.png").string(), alpha);
  cv::Mat wide;
  gray.convertTo(wide, CV_16U, 257.0);
  cv::imwrite((dir / "w.png").string(), wide);
  for (const char* name : {"g.png", "c.png", "a.png", "w.png"}) {
    const cv::Mat1b m = load_gray(dir / name);
    ASSERT_EQ(m.size(), gray.size()) << name;
    EXPECT_LE(cv::norm(m, gray, cv::NORM_INF), 1.0) << name;
  }
}

TEST(Image, BadFilesGiveErrorsNamingFileAndProblem) {
  testing::ScratchDir dir("image-bad");
  std::ofstream(dir / "empty.jpg").close();
  std::ofstream(dir / "text.jpg") << "this is not an image";
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", testing::random_image(64, 64, 2), jpeg);
  std::ofstream(dir / "truncated.jpg", std::ios::binary).write(reinterpret_cast<const char*>(jpeg.data()), 40);
  cv::imwrite((dir / "tiny.png").string(), testing::random_image(17, 40, 3));
  cv::imwrite((dir / "line.png").string(), testing::random_image(1, 300, 3));

  EXPECT_NE(error_of(dir / "missing.jpg").find("no such file"), std::string::npos);
  EXPECT_NE(error_of(dir / "empty.jpg").find("empty file"), std::string::npos);
  EXPECT_NE(error_of(dir / "text.jpg").find("not a decodable image"), std::string::npos);
  EXPECT_NE(error_of(dir / "truncated.jpg").find("truncated"), std::string::npos);
  EXPECT_NE(error_of(dir / "tiny.png").find("smaller than the minimum"), std::string::npos);
  EXPECT_NE(error_of(dir / "line.png").find("1"), std::string::npos);
  EXPECT_NE(error_of(dir / "tiny.png").find("tiny.png"), std::string::npos);
  EXPECT_NE(error_of(dir.path()).find("directory"), std::string::npos);
}

TEST(Image, RealSceneImageLoads) {
  CENTRIST_REQUIRE_SCENE15(root);
  const cv::Mat1b m = load_gray(root / "MITcoast" / "image_0001.jpg");
  EXPECT_EQ(m.cols, 256);
  EXPECT_EQ(m.rows, 256);
}

// Training copies: area-shrunk, never below the smallest usable side nor above the image.
TEST(Image, ScaledCopyShrinksByTheFactorDownToTheSmallestSide) {
  cv::Mat1b gray(60, 100);
  cv::randu(gray, 0, 256);
  const cv::Mat1b half = scaled_copy(gray, 0.5, 18);
  EXPECT_EQ(half.size(), cv::Size(50, 30));
  cv::Mat1b area;
  cv::resize(gray, area, cv::Size(50, 30), 0, 0, cv::INTER_AREA);
  EXPECT_EQ(cv::norm(half, area, cv::NORM_INF), 0.0);
  EXPECT_EQ(scaled_copy(gray, 0.1, 18).size(), cv::Size(18, 18));  // 10 x 6 raised to the smallest side
  EXPECT_EQ(scaled_copy(gray, 0.1, 80).size(), cv::Size(80, 60));  // but never above the image
  EXPECT_EQ(scaled_copy(gray, 1.0, 18).size(), gray.size());
  for (double bad : {0.0, -0.5, 1.5}) EXPECT_THROW(scaled_copy(gray, bad, 18), std::invalid_argument) << bad;
}

}  // namespace
}  // namespace centrist::core
