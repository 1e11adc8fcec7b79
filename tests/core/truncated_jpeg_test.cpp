// A JPEG cut short decodes without error in libjpeg (grey rows): load_gray
// must refuse it, naming the file, and still accept whole JPEGs, JPEGs with
// data after the end-of-image marker, and every 15-scene image.
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/dataset.hpp"
#include "core/errors.hpp"
#include "core/image.hpp"
#include "support/test_support.hpp"

namespace centrist::core {
namespace {
namespace fs = std::filesystem;

std::vector<unsigned char> jpeg_of(const cv::Mat& image, bool progressive = false) {
  std::vector<unsigned char> bytes;
  cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_PROGRESSIVE, progressive ? 1 : 0});
  return bytes;
}

std::string error_of(const std::vector<unsigned char>& bytes) {
  try {
    (void)decode_gray(bytes, "cut.jpg");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TruncatedJpeg, EveryCutAfterTheFirstScanIsRefused) {
  const cv::Mat1b image = testing::synthetic_scene(2, 96, 128, 4);
  for (bool progressive : {false, true}) {
    const std::vector<unsigned char> whole = jpeg_of(image, progressive);
    EXPECT_EQ(error_of(whole), "") << progressive;
    // Cuts from 40% of the file to 2 bytes short of it (2 bytes short drops the EOI marker).
    for (std::size_t keep = whole.size() * 2 / 5; keep + 2 <= whole.size(); keep += 97) {
      const std::string e = error_of({whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(keep)});
      EXPECT_NE(e.find("cut.jpg: truncated JPEG"), std::string::npos) << keep << " of " << whole.size() << ": " << e;
    }
    const std::string e = error_of({whole.begin(), whole.end() - 2});
    EXPECT_NE(e.find("no end-of-image marker"), std::string::npos) << e;
  }
}

TEST(TruncatedJpeg, DataAfterTheEndMarkerAndColourAreAccepted) {
  const cv::Mat1b image = testing::synthetic_scene(1, 64, 80, 5);
  std::vector<unsigned char> bytes = jpeg_of(image);
  const cv::Mat1b expected = decode_gray(bytes, "whole.jpg");
  for (unsigned char c : std::string("trailing bytes some cameras append")) bytes.push_back(c);
  EXPECT_EQ(cv::norm(decode_gray(bytes, "trailing.jpg"), expected, cv::NORM_INF), 0.0);
  cv::Mat colour;
  cv::cvtColor(image, colour, cv::COLOR_GRAY2BGR);
  EXPECT_NO_THROW((void)decode_gray(jpeg_of(colour), "colour.jpg"));
}

TEST(TruncatedJpeg, EmbeddedThumbnailDoesNotHideACutMainImage) {
  // An APP1 segment holding a whole small JPEG (as an EXIF thumbnail does),
  // then the main image cut in half.
  const std::vector<unsigned char> thumb = jpeg_of(testing::random_image(20, 20, 1));
  const std::vector<unsigned char> main = jpeg_of(testing::synthetic_scene(3, 96, 96, 2));
  std::vector<unsigned char> file = {0xFF, 0xD8, 0xFF, 0xE1};
  const std::size_t length = thumb.size() + 2;
  file.push_back(static_cast<unsigned char>(length >> 8));
  file.push_back(static_cast<unsigned char>(length & 0xFF));
  file.insert(file.end(), thumb.begin(), thumb.end());
  file.insert(file.end(), main.begin() + 2, main.end());  // main without its SOI
  EXPECT_EQ(error_of(file), "");
  file.resize(file.size() - main.size() / 2);
  EXPECT_NE(error_of(file).find("truncated JPEG"), std::string::npos);
}

TEST(TruncatedJpeg, EveryScene15ImageLoads) {
  CENTRIST_REQUIRE_SCENE15(root);
  const Dataset data = scan_dataset(root);
  std::size_t loaded = 0;
  for (const auto& im : data.images) {
    EXPECT_NO_THROW((void)load_gray(im.path)) << im.path;
    ++loaded;
  }
  EXPECT_EQ(loaded, 4485u);
}

}  // namespace
}  // namespace centrist::core
