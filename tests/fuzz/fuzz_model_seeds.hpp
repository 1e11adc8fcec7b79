// Small valid model files (bag of words and PACT) as fuzzing seeds.
#pragma once

#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "classifiers/pipeline/train_model.hpp"

inline void write_model_seeds(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const fs::path data = dir / "data";
  for (int c = 0; c < 2; ++c) {
    fs::create_directories(data / std::to_string(c));
    for (int i = 0; i < 6; ++i) {
      cv::Mat1b img(40, 40);
      for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 40; ++x) img(y, x) = static_cast<unsigned char>((((c ? x : y) + i) % 8 < 4) ? 30 : 220);
      cv::imwrite((data / std::to_string(c) / ("i" + std::to_string(i) + ".png")).string(), img);
    }
  }
  const auto dataset = centrist::core::scan_dataset(data);
  std::vector<std::size_t> all(dataset.images.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  centrist::pipeline::LoadOptions load;
  load.gray = true;
  const auto images = centrist::pipeline::load_images(dataset, load, {});
  centrist::pipeline::TrainParams bow;
  bow.codebook.kmeans.k = 4;
  centrist::pipeline::train_model(images, all, bow, {}).save(dir / "bow.cnt");
  bow.classifier = centrist::classifiers::HikLinearSvmParams{};
  centrist::pipeline::train_model(images, all, bow, {}).save(dir / "bow-hik-linear.cnt");
  centrist::pipeline::TrainParams pact;
  pact.encoder = centrist::pipeline::EncoderKind::pact;
  pact.pact.levels = 1;
  pact.pact.components = 4;
  centrist::pipeline::train_model(images, all, pact, {}).save(dir / "pact.cnt");
  fs::remove_all(data);
}
