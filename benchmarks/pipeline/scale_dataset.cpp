// The augmented 15-scene of the scale benchmark (scale_benchmark.sh):
// writes `--count` images, each a random crop (50-100% of the area, aspect
// 3:4 to 4:3), left-right flip (one in two) and scale jitter (0.7x to 1.3x)
// of a source image, into <out>/<class>/ as JPEG (quality 90). Images are
// drawn class by class in turn, so classes stay balanced; image i uses the
// random stream derive_seed(seed, i), so a set is reproducible and a larger
// one contains a smaller one with the same seed. The originals are only
// read: nothing is written into the dataset or the repository.
//
//   scale_dataset --source ../shared/datasets/scene15 --out /tmp/scale-5000 --count 5000 [--seed 1]
//                 [--from-split train|test] [--split ../shared/datasets/scene15-fixed-split.txt]
//
// --from-split takes the sources from one side of a random 100-per-class
// split (seed 0) so that training and test images come from different
// originals. Cost: a decode, a resize and a JPEG encode per image (~3 ms),
// in parallel (TBB); memory: one image per thread.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>

#include "core/dataset.hpp"
#include "core/random.hpp"

namespace {
using namespace centrist;
namespace fs = std::filesystem;

struct Args {
  fs::path source = CENTRIST_SCENE15_DIR;
  fs::path out;
  std::size_t count = 1500;
  std::uint64_t seed = 1;
  std::string from_split;  // empty: all images; train or test
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "scale_dataset: %s needs a value\n", k.c_str());
      std::exit(2);
    }
    const std::string v = argv[++i];
    if (k == "--source") a.source = v;
    else if (k == "--out") a.out = v;
    else if (k == "--count") a.count = std::stoul(v);
    else if (k == "--seed") a.seed = std::stoull(v);
    else if (k == "--from-split") a.from_split = v;
    else {
      std::fprintf(stderr, "scale_dataset: unknown option %s\n", k.c_str());
      std::exit(2);
    }
  }
  if (a.out.empty() || a.count == 0 || (!a.from_split.empty() && a.from_split != "train" && a.from_split != "test")) {
    std::fprintf(stderr, "usage: scale_dataset --out DIR --count N [--source DIR] [--seed S] [--from-split train|test]\n");
    std::exit(2);
  }
  return a;
}

// One augmented copy of `image`, from the stream `rng`.
cv::Mat augment(const cv::Mat& image, core::Rng& rng) {
  const double area = 0.5 + 0.5 * rng.uniform();
  const double aspect = 0.75 + (4.0 / 3.0 - 0.75) * rng.uniform();
  const int w = std::min(image.cols, std::max(16, static_cast<int>(std::sqrt(area * image.cols * image.rows * aspect))));
  const int h = std::min(image.rows, std::max(16, static_cast<int>(std::sqrt(area * image.cols * image.rows / aspect))));
  const int x = static_cast<int>(rng.below(static_cast<std::uint64_t>(image.cols - w + 1)));
  const int y = static_cast<int>(rng.below(static_cast<std::uint64_t>(image.rows - h + 1)));
  cv::Mat crop = image(cv::Rect(x, y, w, h));
  if (rng.below(2) == 1) cv::flip(crop, crop, 1);
  const double scale = 0.7 + 0.6 * rng.uniform();
  // The crop's pixel count is brought back to the original's, then jittered.
  const double to_original = std::sqrt(static_cast<double>(image.cols) * image.rows / (static_cast<double>(w) * h));
  cv::Mat out;
  cv::resize(crop, out, cv::Size(), to_original * scale, to_original * scale,
             to_original * scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  const core::Dataset data = core::scan_dataset(a.source);
  std::vector<std::vector<std::size_t>> by_class(data.class_names.size());
  std::vector<bool> take(data.images.size(), true);
  if (!a.from_split.empty()) {
    const core::Split split = core::random_split(data, 100, 0);
    take.assign(data.images.size(), a.from_split == "test");
    for (std::size_t i : split.train) take[i] = a.from_split == "train";
  }
  for (std::size_t i = 0; i < data.images.size(); ++i)
    if (take[i]) by_class[static_cast<std::size_t>(data.images[i].label)].push_back(i);
  for (const auto& name : data.class_names) fs::create_directories(a.out / name);
  const std::size_t classes = by_class.size();
  tbb::parallel_for(std::size_t{0}, a.count, [&](std::size_t i) {
    core::Rng rng(core::derive_seed(a.seed, i));
    const std::vector<std::size_t>& pool = by_class[i % classes];
    const std::size_t src = pool[rng.below(pool.size())];
    const cv::Mat image = cv::imread(data.images[src].path.string(), cv::IMREAD_GRAYSCALE);
    if (image.empty()) {
      std::fprintf(stderr, "scale_dataset: cannot read %s\n", data.images[src].path.string().c_str());
      std::exit(1);
    }
    char name[64];
    std::snprintf(name, sizeof name, "aug%07zu.jpg", i);
    const fs::path file = a.out / data.class_names[i % classes] / name;
    if (!cv::imwrite(file.string(), augment(image, rng), {cv::IMWRITE_JPEG_QUALITY, 90})) {
      std::fprintf(stderr, "scale_dataset: cannot write %s\n", file.string().c_str());
      std::exit(1);
    }
  });
  std::printf("wrote %zu images of %zu classes to %s\n", a.count, classes, a.out.string().c_str());
  return 0;
}
