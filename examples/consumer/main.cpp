// A deployment through the public API, as an outside project sees it.
//
//   classify MODEL IMAGE...   predicted class and score of each image
//   classify --self-test      trains a small model on generated images,
//                             saves, reloads and checks identical predictions
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "classifiers/pipeline/model.hpp"
#include "classifiers/pipeline/train_model.hpp"

namespace {

cv::Mat1b stripes(bool vertical, int seed) {
  cv::Mat1b m(96, 96);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) m(y, x) = static_cast<unsigned char>(((vertical ? x : y) + seed) % 12 < 6 ? 40 : 210);
  return m;
}

int self_test() {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / "centrist-consumer";
  fs::remove_all(root);
  for (int c = 0; c < 2; ++c) {
    fs::create_directories(root / (c ? "vertical" : "horizontal"));
    for (int i = 0; i < 10; ++i) {
      cv::imwrite((root / (c ? "vertical" : "horizontal") / ("img" + std::to_string(i) + ".png")).string(), stripes(c == 1, i));
    }
  }
  const centrist::core::Dataset data = centrist::core::scan_dataset(root);
  const centrist::pipeline::LoadedImages images = centrist::pipeline::load_images(data, {}, centrist::core::DenseParams{});
  centrist::pipeline::TrainParams params;
  params.codebook.kmeans.k = 8;
  std::vector<std::size_t> all(data.images.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const centrist::Model model = centrist::pipeline::train_model(images, all, params, {});
  model.save(root / "model.cnt");
  const centrist::Model loaded = centrist::Model::load(root / "model.cnt");
  int errors = 0;
  for (int c = 0; c < 2; ++c) {
    const cv::Mat1b image = stripes(c == 1, 3);
    const centrist::Prediction a = model.predict(image);
    const centrist::Prediction b = loaded.predict(image);
    if (a.scores != b.scores) ++errors;
    if (a.label != c) ++errors;
    std::printf("%s -> %s (%.3f)\n", c ? "vertical" : "horizontal", b.class_name.c_str(), b.score);
  }
  fs::remove_all(root);
  std::printf("%s\n", errors == 0 ? "self-test passed" : "self-test FAILED");
  return errors == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--self-test") == 0) return self_test();
  if (argc < 3) {
    std::fprintf(stderr, "usage: classify MODEL IMAGE... | classify --self-test\n");
    return 2;
  }
  try {
    const centrist::Model model = centrist::Model::load(argv[1]);
    for (int i = 2; i < argc; ++i) {
      const cv::Mat image = cv::imread(argv[i], cv::IMREAD_UNCHANGED);
      if (image.empty()) {
        std::fprintf(stderr, "%s: cannot read image\n", argv[i]);
        continue;
      }
      const centrist::Prediction p = model.predict(image);
      std::printf("%s\t%s\t%.4f\n", argv[i], p.class_name.c_str(), p.score);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "classify: %s\n", e.what());
    return 1;
  }
  return 0;
}
