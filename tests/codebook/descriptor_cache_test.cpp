#include "codebook/descriptor_cache.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "bow_test_util.hpp"
#include "codebook/bow_encoder.hpp"
#include "core/dataset.hpp"
#include "core/errors.hpp"
#include "core/image.hpp"

namespace centrist::codebook {
namespace {
namespace fs = std::filesystem;

std::vector<fs::path> dataset_files(const fs::path& root) {
  std::vector<fs::path> files;
  for (const auto& image : core::scan_dataset(root).images) files.push_back(image.path);
  return files;
}

TEST(DescriptorKey, ChangesWithParamsContentAndTime) {
  centrist::testing::ScratchDir dir("cache-key");
  const fs::path file = dir / "a.png";
  cv::imwrite(file.string(), centrist::testing::random_image(40, 40, 1));
  const DescriptorKey k1 = descriptor_key(file, {});
  EXPECT_EQ(k1, descriptor_key(file, {}));
  EXPECT_EQ(k1.hash(), descriptor_key(file, {}).hash());
  EXPECT_NE(k1, descriptor_key(file, {16, 4}));
  EXPECT_NE(k1.hash(), descriptor_key(file, {16, 4}).hash());
  fs::last_write_time(file, fs::last_write_time(file) + std::chrono::seconds(5));
  EXPECT_NE(k1, descriptor_key(file, {}));
  EXPECT_TRUE(fs::path(k1.path).is_absolute());
  EXPECT_THROW(descriptor_key(dir / "missing.png", {}), InputError);
}

TEST(DescriptorCache, EncodingWithTheCacheEqualsEncodingWithout) {
  centrist::testing::ScratchDir dir("cache-encode");
  centrist::testing::write_synthetic_dataset(dir / "data", 3, 4, 80, 96);
  const auto files = dataset_files(dir / "data");
  std::vector<core::DenseDescriptors> direct;
  for (const auto& f : files) direct.push_back(core::dense_centrist(core::load_gray(f)));
  const Codebook cb = testing::hik_codebook(direct, 10, PatchParams{}, 3);
  const BowEncoder encoder(cb);

  DescriptorCache cache(dir / "cache");
  const DescribedSet first = cache.describe(files, {}, cb.dense_params());
  ASSERT_EQ(first.descriptors.image_count(), files.size());
  EXPECT_TRUE(first.failures.empty());
  const RowMatrixXf cached = encoder.encode_all(first.descriptors);
  for (std::size_t i = 0; i < files.size(); ++i) {
    EXPECT_EQ(first.file_index[i], i);
    const std::vector<float> v = encoder.encode(direct[i]);
    ASSERT_TRUE(std::equal(v.begin(), v.end(), cached.row(static_cast<Eigen::Index>(i)).data())) << files[i];
  }
  EXPECT_EQ(cache.stats().computed, files.size());
  EXPECT_EQ(cache.stats().disk_writes, files.size());

  // Again: from memory. A fresh cache on the same folder: from disk.
  const DescribedSet second = cache.describe(files, {}, cb.dense_params());
  EXPECT_EQ(cache.stats().memory_hits, files.size());
  EXPECT_TRUE(second.descriptors == first.descriptors);
  DescriptorCache fresh(dir / "cache");
  const DescribedSet third = fresh.describe(files, {}, cb.dense_params());
  EXPECT_EQ(fresh.stats().disk_hits, files.size());
  EXPECT_EQ(fresh.stats().computed, 0u);
  EXPECT_TRUE(third.descriptors == first.descriptors);
  EXPECT_TRUE(encoder.encode_all(third.descriptors) == cached);
}

TEST(DescriptorCache, ChangingADescriptorParameterInvalidatesIt) {
  centrist::testing::ScratchDir dir("cache-params");
  centrist::testing::write_synthetic_dataset(dir / "data", 2, 3, 70, 90);
  const auto files = dataset_files(dir / "data");
  DescriptorCache cache(dir / "cache");
  const DescribedSet coarse = cache.describe(files, {}, core::DenseParams{16, 8});
  cache.reset_stats();
  const DescribedSet fine = cache.describe(files, {}, core::DenseParams{16, 4});
  EXPECT_EQ(cache.stats().memory_hits, 0u);
  EXPECT_EQ(cache.stats().disk_hits, 0u);
  EXPECT_EQ(cache.stats().computed, files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    EXPECT_GT(fine.descriptors.image(i).patch_count, coarse.descriptors.image(i).patch_count);
    const auto d = core::dense_centrist(core::load_gray(files[i]), core::DenseParams{16, 4});
    EXPECT_EQ(fine.descriptors.unpack(i).histograms, d.histograms);
  }
  // A fresh cache on disk holds both parameter sets side by side.
  DescriptorCache fresh(dir / "cache");
  fresh.describe(files, {}, core::DenseParams{16, 8});
  fresh.describe(files, {}, core::DenseParams{16, 4});
  EXPECT_EQ(fresh.stats().disk_hits, 2 * files.size());
}

TEST(DescriptorCache, AnEditedImageIsDescribedAgain) {
  centrist::testing::ScratchDir dir("cache-edit");
  const fs::path file = dir / "img.png";
  cv::imwrite(file.string(), centrist::testing::synthetic_scene(0, 64, 64, 1));
  DescriptorCache cache(dir / "cache");
  const auto before = cache.describe({file}, {}, {});
  cv::imwrite(file.string(), centrist::testing::synthetic_scene(2, 64, 64, 2));
  fs::last_write_time(file, fs::last_write_time(file) + std::chrono::seconds(3));  // coarse clocks
  cache.reset_stats();
  const auto after = cache.describe({file}, {}, {});
  EXPECT_EQ(cache.stats().computed, 1u);
  EXPECT_FALSE(after.descriptors == before.descriptors);
  EXPECT_EQ(after.descriptors.unpack(0).histograms, core::dense_centrist(core::load_gray(file)).histograms);
}

TEST(DescriptorCache, DamagedCacheFilesAreRecomputed) {
  centrist::testing::ScratchDir dir("cache-damage");
  const fs::path file = dir / "img.png";
  cv::imwrite(file.string(), centrist::testing::synthetic_scene(3, 70, 60, 5));
  {
    DescriptorCache cache(dir / "cache");
    cache.describe({file}, {}, {});
  }
  DescriptorCache probe(dir / "cache");
  const fs::path entry = probe.file_for(descriptor_key(file, {}));
  ASSERT_TRUE(fs::exists(entry));
  {
    std::fstream f(entry, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(200);
    f.put('\x5a');
  }
  const auto set = probe.describe({file}, {}, {});
  EXPECT_EQ(probe.stats().disk_hits, 0u);
  EXPECT_EQ(probe.stats().computed, 1u);
  EXPECT_EQ(set.descriptors.unpack(0).histograms, core::dense_centrist(core::load_gray(file)).histograms);
  // The bad entry was replaced by a good one.
  DescriptorCache again(dir / "cache");
  again.describe({file}, {}, {});
  EXPECT_EQ(again.stats().disk_hits, 1u);
  // An entry written for another key is never served.
  const std::string bytes = encode_cache_entry(descriptor_key(file, {16, 4}), set.descriptors);
  EXPECT_EQ(decode_cache_entry(bytes, descriptor_key(file, {})), nullptr);
  EXPECT_NE(decode_cache_entry(bytes, descriptor_key(file, {16, 4})), nullptr);
  EXPECT_EQ(decode_cache_entry(bytes.substr(0, bytes.size() - 9), descriptor_key(file, {16, 4})), nullptr);
}

TEST(DescriptorCache, UnreadableImagesAreReportedNotThrown) {
  centrist::testing::ScratchDir dir("cache-bad");
  const fs::path good = dir / "good.png";
  const fs::path bad = dir / "bad.png";
  const fs::path tiny = dir / "tiny.png";
  cv::imwrite(good.string(), centrist::testing::random_image(40, 40, 1));
  std::ofstream(bad) << "not an image";
  cv::imwrite(tiny.string(), centrist::testing::random_image(10, 10, 1));
  DescriptorCache cache;  // memory only
  const auto set = cache.describe({bad, good, dir / "missing.png", tiny}, {}, {});
  ASSERT_EQ(set.descriptors.image_count(), 1u);
  EXPECT_EQ(set.file_index, std::vector<std::size_t>{1});
  ASSERT_EQ(set.failures.size(), 3u);
  EXPECT_EQ(set.failures[0].index, 0u);
  EXPECT_NE(set.failures[0].message.find("bad.png"), std::string::npos);
  EXPECT_NE(set.failures[1].message.find("missing.png"), std::string::npos);
  EXPECT_NE(set.failures[2].message.find("tiny.png"), std::string::npos);
  EXPECT_EQ(cache.stats().failures, 3u);
  EXPECT_EQ(cache.memory_entries(), 1u);
  cache.clear_memory();
  EXPECT_EQ(cache.memory_entries(), 0u);
}

}  // namespace
}  // namespace centrist::codebook
