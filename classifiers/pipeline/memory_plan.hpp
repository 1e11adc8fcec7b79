// What `train`, `experiment`, `encode` and `describe` will hold in memory at
// their peak, estimated before any image is decoded, so that a job that
// cannot fit --memory-limit stops at once with a message that says what
// would not fit and what to do, instead of failing (or being killed) an
// hour later.
//
//   MemoryPlan plan = training_memory_plan(params, load, n_train, n_images, side);
//   plan.require_within(limit, "train", "use --classifier hik-linear");
//
// The estimate is an upper-bound-minded sum of the large buffers (items
// below); small ones (models, codebooks, tables) are in the fixed base.
// Per image it assumes a 4:3 image whose shorter side is the working
// resolution (256 px when native: 15-scene's median), 75 non-zero bins per
// patch histogram (measured on 15-scene), and CodebookTrainingParams'
// image cap for the codebook sample. Cost: O(1).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "classifiers/pipeline/loaded_images.hpp"
#include "classifiers/pipeline/train_params.hpp"

namespace centrist::pipeline {

struct MemoryItem {
  std::string what;
  std::uint64_t bytes = 0;
};

struct MemoryPlan {
  std::vector<MemoryItem> items;
  std::uint64_t total() const;
  /// "a (1.2 GiB), b (3.0 MiB), ..." largest first.
  std::string describe() const;
  /// Throws ResourceError when total() > limit: "<command> needs about X
  /// (items) but the memory limit is Y; <advice>, or raise --memory-limit".
  void require_within(std::uint64_t limit, std::string_view command, std::string_view advice) const;
};

/// Fixed base of every command: the program, its libraries, thread stacks,
/// the small objects (64 MiB).
inline constexpr std::uint64_t kBaseMemory = std::uint64_t{64} << 20;

/// Descriptor bytes of one image at working side `side` (0: 256) for `dense`.
std::uint64_t estimated_image_descriptor_bytes(int side, const core::DenseParams& dense);

/// The peak of training `params` on n_train images (before mirror images)
/// of the n_images described at `side`, with extra_feature_rows more feature
/// vectors held beside the training matrix (experiment: every image's, and
/// the copies of the training rows; train: none, the held-out images are
/// encoded once the training matrix is gone).
MemoryPlan training_memory_plan(const TrainParams& params, const LoadOptions& load, std::size_t n_train,
                                std::size_t n_images, int side, std::size_t extra_feature_rows = 0);

/// Store budget and batch size for a memory limit: descriptors in memory up
/// to limit / 8 per store (at most LoadOptions' default, 256 MiB), batches
/// of limit / 16 (at most 64 MiB), at least one image's worth each.
void fit_load_options(LoadOptions& load, std::uint64_t memory_limit);

}  // namespace centrist::pipeline
