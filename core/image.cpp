#include "core/image.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.hpp"
#include "core/file_bytes.hpp"

namespace centrist::core {

cv::Mat1b to_gray8(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("to_gray8: empty image");
  cv::Mat depth8;
  switch (image.depth()) {
    case CV_8U: depth8 = image; break;
    case CV_16U: image.convertTo(depth8, CV_8U, 1.0 / 257.0); break;
    case CV_32F: image.convertTo(depth8, CV_8U, 255.0); break;
    default: throw std::invalid_argument("to_gray8: unsupported pixel depth " + std::to_string(image.depth()));
  }
  cv::Mat1b gray;
  switch (depth8.channels()) {
    case 1: gray = depth8; break;
    case 3: cv::cvtColor(depth8, gray, cv::COLOR_BGR2GRAY); break;
    case 4: cv::cvtColor(depth8, gray, cv::COLOR_BGRA2GRAY); break;
    default:
      throw std::invalid_argument("to_gray8: unsupported channel count " + std::to_string(depth8.channels()));
  }
  return gray.isContinuous() ? gray : cv::Mat1b(gray.clone());
}

cv::Mat1b mirror_image(const cv::Mat1b& gray) {
  cv::Mat1b mirror;
  cv::flip(gray, mirror, 1);
  return mirror;
}

cv::Mat1b scaled_copy(const cv::Mat1b& gray, double factor, int min_side) {
  if (!(factor > 0.0 && factor <= 1.0))
    throw std::invalid_argument("scaled_copy: factor " + std::to_string(factor) + " is not in (0, 1]");
  const auto side = [&](int s) {
    const int wanted = std::max(1, static_cast<int>(std::lround(s * factor)));
    return std::min(s, std::max(wanted, min_side));
  };
  const cv::Size size(side(gray.cols), side(gray.rows));
  if (size == gray.size()) return gray;
  cv::Mat1b copy;
  cv::resize(gray, copy, size, 0, 0, cv::INTER_AREA);
  return copy;
}

namespace {

// libjpeg decodes a JPEG cut short without an error (the missing rows come
// out grey), which would silently give wrong descriptors. A whole JPEG has an
// end-of-image marker (FF D9) after its last start-of-scan marker (FF DA):
// neither can occur inside entropy-coded data (FF is stuffed as FF 00 there),
// and an EXIF thumbnail's markers all come before the main image's scans.
bool is_truncated_jpeg(const std::vector<unsigned char>& b) {
  if (b.size() < 2 || b[0] != 0xFF || b[1] != 0xD8) return false;  // not a JPEG
  std::size_t last_sos = 0, last_eoi = 0;
  bool sos = false, eoi = false;
  for (std::size_t i = 2; i + 1 < b.size(); ++i) {
    if (b[i] != 0xFF) continue;
    if (b[i + 1] == 0xDA) last_sos = i, sos = true;
    if (b[i + 1] == 0xD9) last_eoi = i, eoi = true;
  }
  return sos && (!eoi || last_eoi < last_sos);
}

// Size from a JPEG's start-of-frame marker (any SOFn but DHT, JPG, DAC) or
// a PNG's IHDR chunk; {0, 0} when the header does not say.
cv::Size header_size(const std::vector<unsigned char>& b) {
  const auto be16 = [&](std::size_t i) { return (b[i] << 8) | b[i + 1]; };
  const auto be32 = [&](std::size_t i) { return static_cast<int>((be16(i) << 16) | be16(i + 2)); };
  static const unsigned char png[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (b.size() >= 24 && std::equal(std::begin(png), std::end(png), b.begin()) && b[12] == 'I' && b[15] == 'R') {
    return {be32(16), be32(20)};
  }
  if (b.size() < 4 || b[0] != 0xFF || b[1] != 0xD8) return {};
  for (std::size_t i = 2; i + 9 < b.size();) {
    if (b[i] != 0xFF) return {};
    const int marker = b[i + 1];
    if (marker == 0xFF) { ++i; continue; }  // fill byte
    const bool frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) return {be16(i + 7), be16(i + 5)};
    if (marker == 0xD9 || marker == 0xDA) return {};  // end of image or scan data before a frame
    i += 2 + static_cast<std::size_t>(be16(i + 2));
  }
  return {};
}

}  // namespace

cv::Size read_image_size(const std::filesystem::path& file) {
  // JPEG headers (EXIF with a thumbnail, ICC profiles) stay well below 256 KB.
  const cv::Size s = header_size(read_file_bytes(file, "an image", std::size_t{256} << 10));
  if (s.width > 0 && s.height > 0) return s;
  return load_gray(file).size();
}

cv::Mat1b decode_gray(const std::vector<unsigned char>& bytes, const std::filesystem::path& name) {
  if (bytes.empty()) throw InputError(name, "empty file (0 bytes)");
  if (is_truncated_jpeg(bytes))
    throw InputError(name, "truncated JPEG (" + std::to_string(bytes.size()) + " bytes, no end-of-image marker)");
  cv::Mat decoded;
  try {
    // ANYDEPTH | ANYCOLOR keeps 16-bit and colour so that to_gray8 converts
    // them the same way for every format, and (unlike IMREAD_UNCHANGED, which
    // also keeps alpha) lets OpenCV apply the EXIF orientation. Alpha only
    // ever mattered as a channel to drop.
    decoded = cv::imdecode(bytes, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception& e) {
    throw InputError(name, std::string("cannot decode image (") + e.what() + ")");
  }
  if (decoded.empty()) throw InputError(name, "not a decodable image (unknown format or truncated data)");
  try {
    return to_gray8(decoded);
  } catch (const std::invalid_argument& e) {
    throw InputError(name, e.what());
  }
}

cv::Mat1b load_gray(const std::filesystem::path& file) {
  return decode_gray(read_file_bytes(file, "an image"), file);
}

}  // namespace centrist::core
