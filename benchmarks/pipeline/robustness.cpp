// Robustness of a trained model to the pixel size of its inputs: trains one
// model on the training half of a split (the fixed 15-scene split by
// default) and predicts copies of the test half resized by each scale, in
// memory, through Model::predict (the deployment path: EXIF-free decoded
// pixels, then the model's own image preparation). Resized copies are made
// as a user's photos would come: area interpolation to shrink, bicubic to
// enlarge. Prints one Markdown row per scale: mean per-class and overall
// accuracy, and the share of test images whose label equals the label at
// scale 1.
//
//   robustness [--data DIR] [--split FILE] [--encoder bow|pact] [--kernel euclidean|hik]
//              [--sobel] [--image-size auto|native|N] [--scales 0.5,0.75,1,1.5,2,4]
//              [--no-mirror] [--augment-scales S1,S2,...]
//
// --augment-scales is `centrist train --augment-scales`: the classifier
// also trains on copies of every training image shrunk by each factor
// (pipeline::TrainParams::augment_scales, multi-scale training).
// Cost (15-scene fixed split, 2 cores): training as `centrist train`
// (~30 s for bag of words), then one prediction per test image and scale
// (~0.6 s per 1000 images for bag of words).
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>

#include "classifiers/metrics.hpp"
#include "classifiers/pipeline/train_model.hpp"
#include "core/dataset.hpp"
#include "core/image.hpp"

namespace {
using namespace centrist;
namespace fs = std::filesystem;

struct Args {
  fs::path data = CENTRIST_SCENE15_DIR;
  fs::path split;
  std::string encoder = "bow";
  std::string kernel = "euclidean";
  bool sobel = false;
  bool mirror = true;
  std::string image_size = "auto";
  std::vector<double> scales{0.5, 0.75, 1.0, 1.5, 2.0, 4.0};
  std::vector<double> augment;  // TrainParams::augment_scales
};

std::vector<double> parse_list(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(std::stod(item));
  return out;
}

Args parse_args(int argc, char** argv) {
  Args a;
  if (const char* env = std::getenv("CENTRIST_SCENE15")) a.data = env;
  a.split = a.data.parent_path() / "scene15-fixed-split.txt";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--data") a.data = value();
    else if (arg == "--split") a.split = value();
    else if (arg == "--encoder") a.encoder = value();
    else if (arg == "--kernel") a.kernel = value();
    else if (arg == "--sobel") a.sobel = true;
    else if (arg == "--no-mirror") a.mirror = false;
    else if (arg == "--image-size") a.image_size = value();
    else if (arg == "--scales") a.scales = parse_list(value());
    else if (arg == "--augment-scales") a.augment = parse_list(value());
    else throw std::invalid_argument("unknown argument " + arg);
  }
  return a;
}

pipeline::TrainParams train_params(const Args& a) {
  pipeline::TrainParams p;
  p.encoder = pipeline::encoder_kind_from_string(a.encoder);
  p.codebook.kmeans.kernel = codebook::codebook_kernel_from_string(a.kernel);
  p.pact.sobel = a.sobel;
  p.mirror_training = a.mirror;
  p.resolution = core::ResolutionChoice::parse(a.image_size);
  p.augment_scales = a.augment;
  p.validate();
  return p;
}

cv::Mat1b rescaled(const cv::Mat1b& gray, double scale) {
  if (scale == 1.0) return gray;
  cv::Mat1b out;
  cv::resize(gray, out, cv::Size(), scale, scale, scale < 1.0 ? cv::INTER_AREA : cv::INTER_CUBIC);
  return out;
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse_args(argc, argv);
  const core::Dataset data = core::scan_dataset(args.data);
  const core::Split split = core::read_split_file(data, args.split);
  const pipeline::TrainParams params = train_params(args);
  const core::WorkingResolution resolution = pipeline::training_resolution(params, data, split.train);
  // Every image is loaded (the copies of the test images are not used), as `centrist train --train-per-class` does.
  const pipeline::LoadedImages loaded =
      pipeline::load_images(data, pipeline::load_options_for(params, resolution), params.codebook.sample.dense);
  const pipeline::Model model = pipeline::train_model(loaded, split.train, params, {});

  std::vector<cv::Mat1b> test(split.test.size());
  tbb::parallel_for(std::size_t{0}, test.size(), [&](std::size_t k) { test[k] = core::load_gray(data.images[split.test[k]].path); });
  std::vector<int> truth;
  for (std::size_t i : split.test) truth.push_back(data.images[i].label);

  std::string augment;
  for (double s : args.augment) augment += (augment.empty() ? ", training copies at " : ", ") + std::to_string(s).substr(0, 4);
  std::printf("robustness: %s, %s codebook%s, working resolution %s (%d px), %zu training / %zu test images, %s%s\n\n",
              args.encoder.c_str(), args.kernel.c_str(), args.sobel ? ", Sobel" : "", args.image_size.c_str(),
              model.resolution().side, split.train.size(), split.test.size(), args.mirror ? "mirror" : "no mirror",
              augment.c_str());
  std::printf("| scale | mean per-class %% | overall %% | same label as 1x %% |\n| ---: | ---: | ---: | ---: |\n");
  auto predict_all = [&](double scale) {
    std::vector<int> predicted(test.size());
    tbb::parallel_for(std::size_t{0}, test.size(),
                      [&](std::size_t k) { predicted[k] = model.predict(rescaled(test[k], scale)).label; });
    return predicted;
  };
  const std::vector<int> at_one = predict_all(1.0);
  for (const double scale : args.scales) {
    const std::vector<int> predicted = scale == 1.0 ? at_one : predict_all(scale);
    std::size_t same = 0;
    for (std::size_t k = 0; k < predicted.size(); ++k) same += predicted[k] == at_one[k];
    const classifiers::ConfusionMatrix cm(truth, predicted, model.num_classes());
    std::printf("| %.2f | %.2f | %.2f | %.2f |\n", scale, 100.0 * cm.mean_per_class_accuracy(),
                100.0 * cm.overall_accuracy(), 100.0 * static_cast<double>(same) / static_cast<double>(predicted.size()));
    std::fflush(stdout);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "robustness: %s\n", e.what());
  return 1;
}
