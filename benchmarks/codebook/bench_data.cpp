#include "bench_data.hpp"

#include <algorithm>
#include <vector>

#include "codebook/train_codebook.hpp"
#include "benchmarks/tools/comparison.hpp"

namespace centrist::bench {

codebook::PatchSet scene15_patches(std::size_t max_patches, double fraction, const codebook::PatchParams& params) {
  const auto root = scene15_dir();
  if (!root) return {};
  // About 190 valid patches per image at fraction 1/4: take enough images.
  const auto per_image = static_cast<std::size_t>(std::max(1.0, 900 * fraction * 0.85));
  const std::vector<std::filesystem::path> files = scene15_sample(*root, max_patches / per_image + 16);
  codebook::PatchSampleParams sp;
  sp.patch = params;
  sp.fraction = fraction;
  sp.seed = 2009;
  codebook::PatchSet all = codebook::sample_patches(files, sp);
  if (all.size() <= max_patches) return all;
  codebook::PatchSet out;
  out.reserve(max_patches, max_patches * 80);
  for (std::size_t i = 0; i < max_patches; ++i) out.push_back(all.bins(i), all.values(i), all.nnz(i));
  return out;
}

}  // namespace centrist::bench
