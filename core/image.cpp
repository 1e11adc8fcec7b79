#include "core/image.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.hpp"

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

}  // namespace

cv::Mat1b decode_gray(const std::vector<unsigned char>& bytes, const std::filesystem::path& name,
                      int min_side) {
  if (bytes.empty()) throw InputError(name, "empty file (0 bytes)");
  if (is_truncated_jpeg(bytes))
    throw InputError(name, "truncated JPEG (" + std::to_string(bytes.size()) + " bytes, no end-of-image marker)");
  cv::Mat decoded;
  try {
    // IMREAD_UNCHANGED keeps 16-bit and alpha so that to_gray8 converts them
    // the same way for every format.
    decoded = cv::imdecode(bytes, cv::IMREAD_UNCHANGED | cv::IMREAD_IGNORE_ORIENTATION);
  } catch (const cv::Exception& e) {
    throw InputError(name, std::string("cannot decode image (") + e.what() + ")");
  }
  if (decoded.empty()) throw InputError(name, "not a decodable image (unknown format or truncated data)");
  cv::Mat1b gray;
  try {
    gray = to_gray8(decoded);
  } catch (const std::invalid_argument& e) {
    throw InputError(name, e.what());
  }
  if (gray.cols < min_side || gray.rows < min_side) {
    throw InputError(name, "image is " + std::to_string(gray.cols) + "x" + std::to_string(gray.rows) +
                               ", smaller than the minimum " + std::to_string(min_side) + "x" +
                               std::to_string(min_side) + " (one patch plus the census border)");
  }
  return gray;
}

cv::Mat1b load_gray(const std::filesystem::path& file, int min_side) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw InputError(file, "no such file");
  if (std::filesystem::is_directory(file, ec)) throw InputError(file, "is a directory, not an image");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "cannot open for reading (permission denied?)");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(file, "read error");
  return decode_gray(bytes, file, min_side);
}

}  // namespace centrist::core
