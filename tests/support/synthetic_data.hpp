// Synthetic classification data with the shapes of the project's real
// features, for tests and benchmarks (deterministic from a seed,
// independent of threads):
//
// - synthetic_bow(): bag-of-words spatial pyramids like the main pipeline's
//   (SPEC 4): each image is a grid of patches, each patch a word drawn from
//   its class's word distribution for that part of the image (classes share
//   a Zipf background, each has its own favourite words per region) mixed
//   with a random other class's distribution (so classes overlap), counted
//   into the 31 blocks of a level-2 pyramid (core's layout: level 0, the
//   4 + 1 blocks of level 1, the 16 + 9 of level 2; shifted blocks
//   overlap). Integer counts, K x 31 dimensions (6200 for K = 200), a few
//   hundred non-zeros per vector.
// - synthetic_blobs(): dense Gaussian clusters (spatial-PACT-like real
//   vectors).
//
//   SyntheticData d = synthetic_bow(SyntheticBowParams{});   // 1500 x 6200, 15 classes
//   // d.X (row-major, one image per row), d.labels (0..14, class-major order)
//
// Cost: O(n (patches * levels + dimension)). Memory: the n x d matrix.
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/matrix.hpp"

namespace centrist::testing {

struct SyntheticData {
  kernels::RowMatrixXf X;
  std::vector<int> labels;
};

struct SyntheticBowParams {
  int num_classes = 15;     ///< 15-scene
  int per_class = 100;      ///< 15-scene's training images per class
  int words = 200;          ///< Wu & Rehg's codebook size
  int grid = 18;            ///< patches per side (18 x 18 gives ~690 non-zeros at K = 200)
  int topic_words = 12;     ///< favourite words of a class per image region (our choice)
  double topic_weight = 0.5;    ///< share of patches drawn from the favourite words
  double max_confusion = 0.75;  ///< per image, up to this share of patches follow another class
  std::uint64_t seed = 1;
  /// @throws std::invalid_argument for values out of range.
  void validate() const;
};

/// n = num_classes * per_class rows of words * 31 integer counts.
SyntheticData synthetic_bow(const SyntheticBowParams& params);

/// Gaussian blobs: class centres uniform in [-1, 1]^d times `separation`,
/// unit-variance noise. @throws std::invalid_argument for non-positive sizes.
SyntheticData synthetic_blobs(int num_classes, int per_class, int dimension, double separation, std::uint64_t seed);

/// Rows [0, n) split into a training and a test part, `train_per_class`
/// of each class for training (the first ones in row order).
void split_per_class(const SyntheticData& all, int num_classes, int train_per_class, SyntheticData& train,
                     SyntheticData& test);

}  // namespace centrist::testing
