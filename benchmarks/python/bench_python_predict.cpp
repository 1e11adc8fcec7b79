// The C++ side of the Python predict benchmark: bench_predict.py runs this
// program beside the centrist module on the same model and the same decoded
// images, alternating one prediction run here with one there, and compares
// their throughput (benchmarks/README.md, "Python bindings").
//
//   bench_python_predict MODEL LIST [THREADS]
//
// LIST: one image file per line, decoded with core::load_gray (not timed).
// Then, for every line "run" read from stdin, times one
// Model::predict(std::vector<cv::Mat>) of all the images (parallel over
// images with TBB, on THREADS threads, default all cores) and prints one
// JSON line: {"seconds": s, "labels": [predicted label of each image]}.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "benchmarks/tools/comparison.hpp"
#include "classifiers/pipeline/model.hpp"
#include "core/image.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_python_predict MODEL LIST [THREADS]\n");
    return 2;
  }
  try {
    const centrist::Model model = centrist::Model::load(argv[1]);
    std::ifstream list(argv[2]);
    if (!list) throw std::runtime_error(std::string(argv[2]) + ": cannot open the image list");
    std::vector<cv::Mat> images;
    for (std::string line; std::getline(list, line);) {
      if (!line.empty()) images.push_back(centrist::core::load_gray(line));
    }
    std::unique_ptr<tbb::global_control> threads;
    if (argc > 3 && std::atoi(argv[3]) > 0) {
      threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      static_cast<std::size_t>(std::atoi(argv[3])));
    }
    for (std::string command; std::getline(std::cin, command) && command == "run";) {
      std::vector<centrist::Prediction> predictions;
      const double seconds = centrist::bench::min_seconds([&] { predictions = model.predict(images); }, 1);
      nlohmann::json out{{"seconds", seconds}, {"labels", nlohmann::json::array()}};
      for (const auto& p : predictions) out["labels"].push_back(p.label);
      std::cout << out.dump() << std::endl;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_python_predict: %s\n", e.what());
    return 1;
  }
  return 0;
}
