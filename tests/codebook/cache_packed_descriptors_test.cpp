#include "codebook/cache_packed_descriptors.hpp"

#include <gtest/gtest.h>

#include "support/test_support.hpp"

namespace centrist::codebook {
namespace {

void expect_same(const core::DenseDescriptors& a, const core::DenseDescriptors& b) {
  EXPECT_EQ(a.image_width, b.image_width);
  EXPECT_EQ(a.image_height, b.image_height);
  EXPECT_EQ(a.grid_cols, b.grid_cols);
  EXPECT_EQ(a.grid_rows, b.grid_rows);
  EXPECT_EQ(a.patch_size, b.patch_size);
  EXPECT_EQ(a.histograms, b.histograms);
  EXPECT_EQ(a.centres, b.centres);
  EXPECT_EQ(a.variances, b.variances);
}

TEST(PackedDescriptors, UnpacksExactlyWhatWasAppended) {
  const core::DenseParams grids[] = {{16, 8}, {16, 4}, {12, 8}, {9, 3}, {16, 16}, {8, 12}};
  std::vector<core::DenseDescriptors> originals;
  PackedDescriptors set;
  int seed = 0;
  for (const auto& grid : grids) {
    for (const cv::Size size : {cv::Size(18, 18), cv::Size(61, 47), cv::Size(130, 96)}) {
      const cv::Mat1b img = seed % 3 == 0   ? centrist::testing::random_image(size.height, size.width, seed)
                            : seed % 3 == 1 ? centrist::testing::random_levels_image(size.height, size.width, 2, seed)
                                            : centrist::testing::synthetic_scene(seed, size.height, size.width, seed);
      ++seed;
      if (core::patches_along(size.width, grid) == 0 || core::patches_along(size.height, grid) == 0) continue;
      originals.push_back(core::dense_centrist(img, grid));
      set.append(originals.back());
    }
  }
  ASSERT_EQ(set.image_count(), originals.size());
  core::DenseDescriptors scratch;
  std::size_t patches = 0;
  for (std::size_t i = 0; i < originals.size(); ++i) {
    set.unpack(i, scratch);  // the scratch is reused across sizes
    expect_same(scratch, originals[i]);
    EXPECT_EQ(set.image(i).first_patch, patches);
    patches += originals[i].count();
  }
  EXPECT_EQ(set.patch_count(), patches);
  EXPECT_THROW(set.unpack(originals.size()), std::out_of_range);
}

TEST(PackedDescriptors, IsSmallerThanDenseRowsOnScenes) {
  PackedDescriptors set;
  std::size_t dense_bytes = 0;
  for (int k = 0; k < 5; ++k) {
    const auto d = core::dense_centrist(centrist::testing::synthetic_scene(k, 200, 240, 9 + k));
    dense_bytes += d.histograms.size() * sizeof(std::uint16_t);
    set.append(d);
  }
  set.shrink_to_fit();
  // 1 + 4 bytes per patch and 2 per non-zero bin, against 512 per dense row.
  const std::size_t content = 5 * set.patch_count() + 2 * set.entry_count() + set.image_count() * sizeof(PackedImageInfo);
  EXPECT_EQ(set.memory_bytes(), content);
  EXPECT_LT(set.memory_bytes(), dense_bytes * 6 / 10) << set.entry_count() / set.patch_count() << " bins per patch";
}

TEST(PackedDescriptors, AppendingSetsConcatenates) {
  PackedDescriptors a, b, all;
  const auto d0 = core::dense_centrist(centrist::testing::random_image(40, 50, 1));
  const auto d1 = core::dense_centrist(centrist::testing::random_image(70, 33, 2));
  const auto d2 = core::dense_centrist(centrist::testing::random_image(33, 70, 3));
  a.append(d0);
  b.append(d1);
  b.append(d2);
  all.append(d0);
  all.append(d1);
  all.append(d2);
  a.append(b);
  EXPECT_TRUE(a == all);
  expect_same(a.unpack(2), d2);
}

TEST(PackedDescriptors, RejectsInconsistentInput) {
  PackedDescriptors set;
  auto d = core::dense_centrist(centrist::testing::random_image(60, 60, 4));
  auto moved = d;
  moved.centres[3].x += 1;  // not on the grid
  EXPECT_THROW(set.append(moved), std::invalid_argument);
  auto short_rows = d;
  short_rows.histograms.pop_back();
  EXPECT_THROW(set.append(short_rows), std::invalid_argument);
  auto wrong_sum = d;
  wrong_sum.histograms[5] += 1;
  EXPECT_THROW(set.append(wrong_sum), std::invalid_argument);
  EXPECT_EQ(set.image_count(), 0u);  // failed appends leave nothing behind
  EXPECT_EQ(set.patch_count(), 0u);
  EXPECT_THROW(set.append(core::dense_centrist(centrist::testing::random_image(60, 60, 4), core::DenseParams{20, 8})),
               std::invalid_argument);  // 400 pixels: counts would not fit
  set.append(d);
  EXPECT_EQ(set.image_count(), 1u);
}

TEST(PackedDescriptors, FromPartsChecksTheBuffers) {
  PackedDescriptors set;
  set.append(core::dense_centrist(centrist::testing::random_image(50, 44, 5)));
  auto rebuilt = PackedDescriptors::from_parts(set.images(), set.nnz_minus_one(), set.entries(), set.variances());
  EXPECT_TRUE(rebuilt == set);
  auto entries = set.entries();
  std::swap(entries[0], entries[1]);  // bins out of order
  EXPECT_THROW(PackedDescriptors::from_parts(set.images(), set.nnz_minus_one(), entries, set.variances()),
               std::invalid_argument);
  entries = set.entries();
  entries[0] = static_cast<std::uint16_t>(entries[0] + 0x100);  // count no longer sums to 256
  EXPECT_THROW(PackedDescriptors::from_parts(set.images(), set.nnz_minus_one(), entries, set.variances()),
               std::invalid_argument);
  auto nnz = set.nnz_minus_one();
  nnz.pop_back();
  EXPECT_THROW(PackedDescriptors::from_parts(set.images(), nnz, set.entries(), set.variances()), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::codebook
