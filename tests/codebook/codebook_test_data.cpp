#include "codebook_test_data.hpp"

#include <algorithm>

#include "core/dense_grid.hpp"
#include "core/random.hpp"
#include "support/test_support.hpp"

namespace centrist::codebook::testdata {

PatchSet separated_clusters(int clusters, int per_cluster, std::uint64_t seed, std::vector<int>& truth) {
  core::Rng rng(seed);
  PatchSet out;
  truth.clear();
  const int span = kPatchDims / clusters;
  for (int p = 0; p < per_cluster; ++p) {
    for (int c = 0; c < clusters; ++c) {
      std::uint16_t row[kPatchDims] = {};
      // Cluster c lives on bins [c * span, (c + 1) * span): a fixed profile plus noise.
      for (int d = 0; d < span; ++d) {
        const int base = 2 + (d * 7 + c * 3) % 11;
        const int noise = static_cast<int>(rng.below(5)) - 2;
        row[c * span + d] = static_cast<std::uint16_t>(std::max(1, base + noise));
      }
      out.push_back_dense(row);
      truth.push_back(c);
    }
  }
  return out;
}

PatchSet scene_patches(std::size_t max_patches, std::uint64_t seed, const PatchParams& params) {
  PatchSet out;
  for (int image = 0; out.size() < max_patches; ++image) {
    const cv::Mat1b gray = centrist::testing::synthetic_scene(image % 5, 64 + 8 * (image % 3), 72, seed + static_cast<std::uint64_t>(image));
    const core::DenseDescriptors d = core::dense_centrist(gray, core::DenseParams{});
    std::uint8_t b[kPatchDims];
    std::uint16_t v[kPatchDims];
    for (std::size_t i = 0; i < d.count() && out.size() < max_patches; ++i) {
      const int z = preprocess_patch(d.row(i), d.variances[i], params, b, v);
      if (z > 0) out.push_back(b, v, z);
    }
    if (image > 10000) break;
  }
  return out;
}

}  // namespace centrist::codebook::testdata
