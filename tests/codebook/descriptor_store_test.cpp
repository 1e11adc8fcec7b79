#include "codebook/descriptor_store.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "codebook/bow_encoder.hpp"
#include "codebook/cache_sample_patches.hpp"
#include "codebook/feature_file.hpp"
#include "core/dense_grid.hpp"
#include "core/errors.hpp"
#include "support/test_support.hpp"

namespace centrist::codebook {
namespace {
namespace fs = std::filesystem;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Twelve images of different sizes (so records differ in length).
PackedDescriptors some_images() {
  PackedDescriptors set;
  for (int i = 0; i < 12; ++i) {
    set.append(core::dense_centrist(centrist::testing::synthetic_scene(i % 5, 48 + 8 * (i % 3), 56 + 4 * i, 900 + i)));
  }
  return set;
}

// The same images appended one at a time, in reverse, then selected back
// into their order: what load_images does with parallel appends.
DescriptorStore store_of(const PackedDescriptors& set, std::uint64_t budget) {
  DescriptorStore store(budget, fs::temp_directory_path());
  std::vector<std::size_t> slot(set.image_count());
  for (std::size_t k = set.image_count(); k-- > 0;) {
    PackedDescriptors one;
    one.append(set.unpack(k));
    slot[k] = store.append(one);
  }
  store.select(slot);
  return store;
}

std::vector<std::size_t> all_of(const PackedDescriptors& set) {
  std::vector<std::size_t> all(set.image_count());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return all;
}

TEST(DescriptorStore, SpillsBeyondItsBudgetAndGivesTheImagesBack) {
  const PackedDescriptors set = some_images();
  const DescriptorStore memory = store_of(set, DescriptorStore::kUnlimited);
  const DescriptorStore disk = store_of(set, 4096);  // less than two images
  EXPECT_FALSE(memory.on_disk());
  EXPECT_TRUE(disk.on_disk());
  EXPECT_EQ(disk.memory_bytes(), 0u);
  std::uint64_t bytes = 0;
  for (const auto& info : set.images()) bytes += packed_image_bytes(info);
  EXPECT_EQ(disk.disk_bytes(), bytes);
  EXPECT_EQ(memory.memory_bytes(), bytes);
  ASSERT_EQ(disk.image_count(), set.image_count());
  const std::vector<std::size_t> pick = {5, 0, 11, 5, 3};
  EXPECT_TRUE(disk.load(pick) == memory.load(pick));
  const PackedDescriptors back = disk.load(all_of(set));
  EXPECT_TRUE(back == set);
  for (std::size_t i = 0; i < set.image_count(); ++i) {
    EXPECT_EQ(disk.image(i).patch_count, set.image(i).patch_count);
    EXPECT_EQ(disk.image(i).grid_cols, set.image(i).grid_cols);
  }
  EXPECT_THROW(disk.image(12), std::out_of_range);
  EXPECT_THROW(const_cast<DescriptorStore&>(disk).select({12}), std::out_of_range);
}

TEST(DescriptorStore, BatchesCoverTheImagesInOrderWithinTheirByteSize) {
  const PackedDescriptors set = some_images();
  const DescriptorStore disk = store_of(set, 0);
  const std::vector<std::size_t> images = {2, 7, 1, 9, 4, 11, 0};
  const std::uint64_t batch_bytes = 2 * packed_image_bytes(set.image(11));
  std::size_t next = 0, batches = 0;
  disk.for_each_batch(images, batch_bytes, [&](const PackedDescriptors& b, const std::vector<std::size_t>& rows,
                                               std::size_t first) {
    EXPECT_EQ(first, next);
    std::uint64_t bytes = 0;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      EXPECT_EQ(b.unpack(rows[k]).histograms, set.unpack(images[first + k]).histograms);
      bytes += packed_image_bytes(b.image(rows[k]));
    }
    EXPECT_TRUE(rows.size() == 1 || bytes <= batch_bytes);
    next += rows.size();
    ++batches;
  });
  EXPECT_EQ(next, images.size());
  EXPECT_GT(batches, 2u);
}

TEST(DescriptorStore, SampleAndEncodingFromDiskBatchesEqualTheInMemoryOnes) {
  const PackedDescriptors set = some_images();
  const DescriptorStore disk = store_of(set, 0);
  const std::vector<std::size_t> train = {3, 8, 0, 10, 5, 1};
  CodebookTrainingParams params;
  params.sample.seed = 5;
  params.sample.fraction = 0.5;
  params.kmeans.k = 6;
  params.kmeans.max_iterations = 4;
  const std::uint64_t small = packed_image_bytes(set.image(0));  // about one image per batch
  const KMeansResult in_memory = train_codebook_packed(set, train, params);
  const KMeansResult stored = train_codebook_stored(disk, train, params, small);
  EXPECT_EQ(stored.labels, in_memory.labels);
  EXPECT_EQ(stored.codebook.quantised_centres(), in_memory.codebook.quantised_centres());

  const BowEncoder encoder(in_memory.codebook);
  const std::vector<std::size_t> rows = {11, 2, 2, 7, 0};
  const RowMatrixXf expected = encoder.encode_images(set, rows);
  EXPECT_TRUE(encoder.encode_stored(disk, rows, small) == expected);
  EXPECT_TRUE(encoder.encode_stored(store_of(set, DescriptorStore::kUnlimited), rows, small) == expected);
}

TEST(DescriptorStore, UnwritableSpillFolderIsAClearError) {
  DescriptorStore store(0, "/nonexistent-centrist-folder");
  PackedDescriptors one;
  one.append(core::dense_centrist(centrist::testing::synthetic_scene(0, 40, 40, 1)));
  try {
    store.append(one);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-centrist-folder"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("TMPDIR"), std::string::npos) << e.what();
  }
}

// The streamed writer's bytes are write_features' for the same rows, in
// every format, whatever the batches.
TEST(FeatureFileWriter, WritesTheBytesOfWriteFeatures) {
  centrist::testing::ScratchDir dir("feature-writer");
  FeatureTable table;
  table.class_names = {"a", "b,c"};
  table.metadata = {{"encoder", "bow"}, {"words", "3"}};
  table.features.resize(2500, 7);  // more than one 1024-row chunk
  for (Eigen::Index r = 0; r < table.features.rows(); ++r) {
    for (Eigen::Index c = 0; c < 7; ++c) table.features(r, c) = static_cast<float>(r * 7 + c) / 3.0f;
    table.paths.push_back("img/" + std::to_string(r) + ".png");
    table.labels.push_back(static_cast<int>(r % 3) - 1);
  }
  for (FeatureFormat format : {FeatureFormat::binary, FeatureFormat::csv, FeatureFormat::npy}) {
    const fs::path whole = dir / ("whole." + to_string(format)), streamed = dir / ("streamed." + to_string(format));
    write_features(whole, table, format);
    FeatureTable header;
    header.class_names = table.class_names;
    header.metadata = table.metadata;
    // Budgets: every row in memory; spilled from the third batch on.
    for (const std::uint64_t budget : {std::uint64_t{1} << 20, std::uint64_t{2500 * 7 * 4 / 2}}) {
      SCOPED_TRACE(budget);
      FeatureFileWriter writer(streamed, format, header, 7, dir.path(), budget);
      for (Eigen::Index first = 0; first < 2500; first += 999) {
        const Eigen::Index n = std::min<Eigen::Index>(999, 2500 - first);
        writer.append(table.features.middleRows(first, n),
                      {table.paths.begin() + first, table.paths.begin() + first + n},
                      {table.labels.begin() + first, table.labels.begin() + first + n});
      }
      EXPECT_EQ(writer.spilled(), budget < 2500 * 7 * 4);
      EXPECT_FALSE(fs::exists(streamed));  // only finish() writes the target
      writer.finish();
      EXPECT_EQ(read_bytes(whole), read_bytes(streamed)) << to_string(format);
      if (format == FeatureFormat::npy) {
        EXPECT_EQ(read_bytes(npy_labels_path(whole)), read_bytes(npy_labels_path(streamed)));
      }
      fs::remove(streamed);
      if (format == FeatureFormat::npy) fs::remove(npy_labels_path(streamed));
    }
  }
  FeatureTable header;
  FeatureFileWriter writer(dir / "bad.cfeat", FeatureFormat::binary, header, 3);
  EXPECT_THROW(writer.append(RowMatrixXf(2, 4), {"x", "y"}, {-1, -1}), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::codebook
