// Test images for the core benchmarks: a real 15-scene image when the
// dataset is present (the histograms of real scenes have long runs of equal
// census values, which random noise does not), else a deterministic
// synthetic scene (smooth shading, edges and noise).
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace centrist::bench {

/// A gray image of exactly rows x cols pixels: the first 15-scene image
/// resized (area interpolation when shrinking, linear when enlarging), or
/// the synthetic scene when the dataset is absent. `source` receives a
/// description of where it comes from.
cv::Mat1b bench_image(int rows, int cols, std::string* source = nullptr);

}  // namespace centrist::bench
