#include "core/image_input.hpp"

#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/errors.hpp"
#include "support/test_support.hpp"

namespace centrist::core {
namespace {
namespace fs = std::filesystem;

// A JPEG of `image` carrying an EXIF orientation tag (APP1 right after the
// start-of-image marker, a little-endian TIFF block with one IFD0 entry).
std::vector<unsigned char> jpeg_with_orientation(const cv::Mat1b& image, int orientation) {
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95});
  const std::vector<unsigned char> app1 = {
      0xFF, 0xE1, 0x00, 0x22, 'E', 'x', 'i', 'f', 0, 0,                        // marker, length 34, "Exif\0\0"
      'I', 'I', 0x2A, 0x00, 0x08, 0x00, 0x00, 0x00,                            // TIFF header, IFD0 at 8
      0x01, 0x00,                                                              // one entry
      0x12, 0x01, 0x03, 0x00, 0x01, 0x00, 0x00, 0x00,                          // Orientation, SHORT, count 1
      static_cast<unsigned char>(orientation), 0x00, 0x00, 0x00,               // value
      0x00, 0x00, 0x00, 0x00};                                                 // no next IFD
  jpeg.insert(jpeg.begin() + 2, app1.begin(), app1.end());
  return jpeg;
}

// Left half dark, right half bright, a bright bar along the top: every
// rotation and flip gives a different image.
cv::Mat1b asymmetric(int rows, int cols) {
  cv::Mat1b m(rows, cols, static_cast<unsigned char>(40));
  m(cv::Rect(cols / 2, 0, cols - cols / 2, rows)).setTo(200);
  m(cv::Rect(0, 0, cols, rows / 8)).setTo(250);
  return m;
}

TEST(ImageInput, ExifOrientationIsApplied) {
  const cv::Mat1b image = asymmetric(48, 80);
  std::vector<unsigned char> plain;
  cv::imencode(".jpg", image, plain, {cv::IMWRITE_JPEG_QUALITY, 95});
  const cv::Mat1b upright = decode_gray(plain, "plain.jpg");
  // EXIF 6: the camera was turned; displaying the image rotates it 90 degrees clockwise.
  cv::Mat1b expected;
  cv::rotate(upright, expected, cv::ROTATE_90_CLOCKWISE);
  const cv::Mat1b turned = decode_gray(jpeg_with_orientation(image, 6), "turned.jpg");
  ASSERT_EQ(turned.size(), cv::Size(48, 80));
  EXPECT_EQ(cv::norm(turned, expected, cv::NORM_INF), 0.0);
  // 3: upside down; 1: as stored.
  cv::rotate(upright, expected, cv::ROTATE_180);
  EXPECT_EQ(cv::norm(decode_gray(jpeg_with_orientation(image, 3), "180.jpg"), expected, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(decode_gray(jpeg_with_orientation(image, 1), "1.jpg"), upright, cv::NORM_INF), 0.0);
}

TEST(ImageInput, FileAndPixelsInMemoryGiveTheSameImage) {
  testing::ScratchDir dir("image-input-same");
  const std::vector<unsigned char> jpeg = jpeg_with_orientation(asymmetric(64, 96), 8);
  std::ofstream(dir / "p.jpg", std::ios::binary).write(reinterpret_cast<const char*>(jpeg.data()),
                                                        static_cast<std::streamsize>(jpeg.size()));
  const ImageParams params{WorkingResolution{48}, kMinImageSide};
  const cv::Mat1b from_file = read_image(dir / "p.jpg", params);
  const cv::Mat1b from_pixels = prepare_image(decode_gray(jpeg, "p.jpg"), params, "p.jpg");
  EXPECT_EQ(from_file.size(), WorkingResolution{48}.size_for({64, 96}));
  EXPECT_EQ(cv::norm(from_file, from_pixels, cv::NORM_INF), 0.0);
}

TEST(ImageInput, SizeIsReadFromTheHeaderOrByDecoding) {
  testing::ScratchDir dir("image-input-size");
  const cv::Mat1b image = testing::random_image(37, 91, 2);
  for (const char* name : {"a.jpg", "a.png", "a.bmp", "a.tif"}) {
    ASSERT_TRUE(cv::imwrite((dir / name).string(), image)) << name;
    EXPECT_EQ(read_image_size(dir / name), cv::Size(91, 37)) << name;
  }
  std::ofstream(dir / "bad.jpg") << "no image";
  EXPECT_THROW((void)read_image_size(dir / "bad.jpg"), InputError);
  EXPECT_THROW((void)read_image_size(dir / "missing.png"), InputError);
}

TEST(ImageInput, TooSmallBeforeOrAfterResizingIsRefusedNamingTheImage) {
  const ImageParams params{WorkingResolution{64}, 18};
  // A 20x20 thumbnail is above the 18 px minimum and smaller than the working size: kept as it is.
  EXPECT_EQ(prepare_image(testing::random_image(20, 20, 1), params, "t").size(), cv::Size(20, 20));
  try {
    (void)prepare_image(testing::random_image(17, 200, 1), params, "thin.png");
    FAIL() << "17 px is below the minimum";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("thin.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("200x17"), std::string::npos) << e.what();
  }
  // 30 x 600 is wide enough as it comes, but 14 px tall at 64 px working resolution.
  EXPECT_THROW((void)prepare_image(testing::random_image(30, 600, 1), params, "strip"), InputError);
  EXPECT_THROW((void)prepare_image(cv::Mat(), params, "empty"), InputError);
  EXPECT_THROW((void)prepare_image(cv::Mat(30, 30, CV_64F, cv::Scalar(0)), params, "double"), InputError);
}

TEST(ImageInput, FailuresAreCollectedInIndexOrderWhateverTheThreads) {
  const auto failures = for_each_input(100, "test", [](std::size_t i) {
    if (i % 7 == 3) throw InputError("item" + std::to_string(i), "odd one");
  });
  ASSERT_EQ(failures.size(), 14u);
  for (std::size_t k = 0; k < failures.size(); ++k) {
    EXPECT_EQ(failures[k].index, 7 * k + 3);
    EXPECT_EQ(failures[k].problem, "odd one");
    EXPECT_EQ(failures[k].message, "item" + std::to_string(7 * k + 3) + ": odd one");
  }
  EXPECT_THROW(for_each_input(3, "test", [](std::size_t) { throw std::logic_error("a bug"); }), std::logic_error);
}

TEST(ImageInput, ResolutionChoiceParsesItsThreeForms) {
  EXPECT_TRUE(ResolutionChoice::parse("auto").automatic);
  EXPECT_EQ(ResolutionChoice::parse("native"), (ResolutionChoice{false, {}}));
  EXPECT_EQ(ResolutionChoice::parse("320"), (ResolutionChoice{false, {320}}));
  for (const char* bad : {"", "0", "-5", "12", "256px", "big", "99999"}) {
    EXPECT_THROW((void)ResolutionChoice::parse(bad), std::invalid_argument) << bad;
  }
  for (const char* text : {"auto", "native", "320"}) EXPECT_EQ(ResolutionChoice::parse(text).to_string(), text);
}

TEST(ImageInput, MedianResolutionSkipsUnreadableFiles) {
  testing::ScratchDir dir("image-input-median");
  cv::imwrite((dir / "a.png").string(), testing::random_image(100, 100, 1));
  cv::imwrite((dir / "b.png").string(), testing::random_image(200, 200, 1));
  cv::imwrite((dir / "c.png").string(), testing::random_image(300, 300, 1));
  std::ofstream(dir / "bad.png") << "x";
  EXPECT_EQ(median_resolution({dir / "a.png", dir / "bad.png", dir / "b.png", dir / "c.png"}).side, 200);
  EXPECT_THROW((void)median_resolution({dir / "bad.png"}), InputError);
}

}  // namespace
}  // namespace centrist::core
