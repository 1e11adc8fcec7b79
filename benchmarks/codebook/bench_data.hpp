// 15-scene patches for the codebook benchmarks: the same sample in every
// program (images round-robin over the classes, a fixed random fraction of
// each image's valid patches, default preprocessing), capped at
// `max_patches`. Empty when the dataset is absent.
#pragma once

#include <cstddef>

#include "codebook/patch_set.hpp"

namespace centrist::bench {

/// Up to max_patches preprocessed patches sampled from 15-scene with
/// fraction `fraction` per image.
codebook::PatchSet scene15_patches(std::size_t max_patches, double fraction = 0.25,
                                   const codebook::PatchParams& params = {});

}  // namespace centrist::bench
