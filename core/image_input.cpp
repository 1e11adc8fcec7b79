#include "core/image_input.hpp"

#include <charconv>
#include <optional>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "core/errors.hpp"

namespace centrist::core {
namespace {

std::string size_text(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

}  // namespace

void ImageParams::validate() const {
  resolution.validate();
  if (min_side < 3) {
    throw std::invalid_argument("ImageParams: min_side " + std::to_string(min_side) +
                                " is below 3 (the census transform's 3x3 neighbourhood)");
  }
}

cv::Mat1b prepare_image(const cv::Mat& image, const ImageParams& params, const std::filesystem::path& name) {
  if (image.empty()) throw InputError(name, "empty image (no pixels)");
  cv::Mat1b gray;
  try {
    gray = to_gray8(image);
  } catch (const std::invalid_argument& e) {
    throw InputError(name, e.what());
  }
  if (gray.cols < params.min_side || gray.rows < params.min_side) {
    throw InputError(name, "image is " + size_text(gray.size()) + ", smaller than the minimum " +
                               size_text({params.min_side, params.min_side}) + " (one patch plus the census border)");
  }
  const cv::Mat1b working = params.resolution.apply(gray);
  if (working.cols < params.min_side || working.rows < params.min_side) {
    const std::string at = params.resolution.native()
                               ? std::string()
                               : " at the working resolution (" + size_text(gray.size()) + " resized for " +
                                     std::to_string(params.resolution.side) + " px)";
    throw InputError(name, "image is " + size_text(working.size()) + at + ", smaller than the " +
                               std::to_string(params.min_side) + " pixels per side the encoder needs");
  }
  return working;
}

cv::Mat1b read_image(const std::filesystem::path& file, const ImageParams& params) {
  return prepare_image(load_gray(file), params, file);
}

WorkingResolution median_resolution(const std::vector<std::filesystem::path>& files) {
  std::vector<cv::Size> sizes(files.size());
  tbb::parallel_for(std::size_t{0}, files.size(), [&](std::size_t i) {
    try {
      sizes[i] = read_image_size(files[i]);
    } catch (const InputError&) {
      sizes[i] = cv::Size();
    }
  });
  std::erase_if(sizes, [](cv::Size s) { return s.area() == 0; });
  if (sizes.empty()) {
    throw InputError(files.empty() ? std::filesystem::path("(no files)") : files.front(),
                     "cannot choose a working resolution: no training image size could be read");
  }
  return WorkingResolution::median_of(sizes);
}

ResolutionChoice ResolutionChoice::parse(std::string_view text) {
  if (text == "auto") return {};
  if (text == "native") return {false, {}};
  int side = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), side);
  ResolutionChoice choice{false, {side}};
  if (ec != std::errc() || end != text.data() + text.size() || side == 0) {
    throw std::invalid_argument("image size must be auto, native or a side in pixels, got '" + std::string(text) + "'");
  }
  choice.validate();
  return choice;
}

std::string ResolutionChoice::to_string() const {
  if (automatic) return "auto";
  return fixed.native() ? "native" : std::to_string(fixed.side);
}

WorkingResolution ResolutionChoice::resolve(const std::vector<std::filesystem::path>& files) const {
  return automatic ? median_resolution(files) : fixed;
}

std::vector<ImageFailure> for_each_input(std::size_t n, std::string_view task,
                                         const std::function<void(std::size_t)>& work, Progress& progress) {
  std::vector<std::optional<InputError>> errors(n);
  {
    ProgressTask progress_task(progress, task, n);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      try {
        work(i);
      } catch (const InputError& e) {
        errors[i] = e;
      }
      progress_task.advance();
    });
  }
  std::vector<ImageFailure> failures;
  for (std::size_t i = 0; i < n; ++i) {
    if (errors[i]) failures.push_back({i, errors[i]->what(), errors[i]->problem()});
  }
  return failures;
}

std::vector<ImageFailure> for_each_image(const std::vector<std::filesystem::path>& files, const ImageParams& params,
                                         std::string_view task,
                                         const std::function<void(std::size_t, const cv::Mat1b&)>& use,
                                         Progress& progress) {
  params.validate();
  return for_each_input(files.size(), task, [&](std::size_t i) { use(i, read_image(files[i], params)); }, progress);
}

}  // namespace centrist::core
