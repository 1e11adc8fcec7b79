// Dense CENTRIST descriptors computed once per image and reused: by every
// split of an experiment, by `centrist codebook` then `centrist encode`, by
// repeated runs. Entries are keyed by the image's path, size and
// modification time and by the descriptor parameters, so that editing an
// image or changing --patch/--step never serves stale descriptors.
//
//   DescriptorCache cache(".centrist-cache");           // or DescriptorCache{} for memory only
//   DescribedSet set = cache.describe(files, core::DenseParams{}, progress);
//   for (std::size_t i = 0; i < set.descriptors.image_count(); ++i)
//     use(files[set.file_index[i]], set.descriptors.unpack(i));
//
// Two layers: in memory (a PackedDescriptors per image, kept for the life of
// the cache object unless keep_in_memory is off) and, when a folder is
// given, on disk (one file per image, named by the key's hash; the full key
// is stored inside and compared, and a CRC-32 guards the content: a damaged
// or mismatching file is a miss, recomputed and rewritten atomically).
// The on-disk layout is documented in docs/formats.md ("descriptor cache").
//
// Cost: a miss is a decode plus core::dense_centrist (~0.2 ms for a 15-scene
// image); a disk hit reads ~140 KB (~0.05 ms from the page cache); a memory
// hit copies the packed patches. Misses and disk hits run in parallel (TBB,
// one task per image); results are in input order whatever the threads.
// Memory: about 155 bytes per patch per layer (cache_packed_descriptors.hpp),
// ~0.65 GB for all of 15-scene in memory plus the returned set.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "codebook/cache_packed_descriptors.hpp"
#include "core/image_input.hpp"
#include "core/dense_grid.hpp"
#include "core/progress.hpp"

namespace centrist::codebook {

/// Version of the descriptor definition (core/dense_grid.hpp). Bump it when
/// the descriptors computed for the same image and parameters change, so
/// that old cache files are recomputed.
inline constexpr std::uint32_t kDescriptorVersion = 2;

struct DescriptorKey {
  std::string path;             ///< absolute, lexically normal
  std::uintmax_t file_size = 0;
  std::int64_t mtime_ns = 0;    ///< last write time, ns since the file clock's epoch
  core::DenseParams params;
  core::WorkingResolution resolution;  ///< the images are described at it
  std::uint32_t descriptor_version = kDescriptorVersion;

  bool operator==(const DescriptorKey&) const = default;
  /// Canonical text of every field (stored in cache files and compared).
  std::string to_string() const;
  /// 64-bit FNV-1a of to_string(): the cache file name.
  std::uint64_t hash() const;
};

/// Key of an image file now.
/// @throws InputError naming the file when it does not exist or cannot be examined.
DescriptorKey descriptor_key(const std::filesystem::path& file, const core::DenseParams& params,
                             const core::WorkingResolution& resolution = {});

struct DescribedSet {
  PackedDescriptors descriptors;            ///< one image per file that could be described, input order
  std::vector<std::size_t> file_index;      ///< descriptors image i -> index into the input files
  std::vector<core::ImageFailure> failures; ///< files that could not be described, ascending index
};

struct CacheStats {
  std::size_t memory_hits = 0;
  std::size_t disk_hits = 0;
  std::size_t computed = 0;   ///< misses (described from the image)
  std::size_t disk_writes = 0;
  std::size_t failures = 0;   ///< unreadable images
  bool operator==(const CacheStats&) const = default;
};

class DescriptorCache {
 public:
  /// Memory only.
  DescriptorCache() = default;
  /// With an on-disk layer in `directory` (created when missing).
  /// @param keep_in_memory also keep entries in memory (set it off when the
  ///        caller keeps the returned set itself, to hold the data once).
  /// @throws InputError naming the folder when it cannot be created.
  explicit DescriptorCache(std::filesystem::path directory, bool keep_in_memory = true);

  /// Descriptors of `files` (read with core::read_image at `image`'s
  /// working resolution, described with core::dense_centrist). Images that cannot be read are reported in
  /// `failures`, not thrown; Cancelled from `progress` propagates. A cache
  /// file that cannot be written is not an error (the result is complete
  /// anyway); it is counted as no disk write.
  /// @throws std::invalid_argument for invalid params.
  DescribedSet describe(const std::vector<std::filesystem::path>& files, const core::ImageParams& image,
                        const core::DenseParams& params, Progress& progress = no_progress());

  const std::filesystem::path& directory() const noexcept { return directory_; }
  /// Counters since construction (or reset_stats).
  CacheStats stats() const;
  void reset_stats();
  std::size_t memory_entries() const;
  void clear_memory();

  /// Path of the cache file of `key` (in directory()).
  std::filesystem::path file_for(const DescriptorKey& key) const;

 private:
  struct Lookup;  // one describe() call's bookkeeping (descriptor_cache.cpp)
  void find_in_memory(Lookup& look) const;
  DescribedSet assemble(Lookup& look);
  struct KeyHash {
    std::size_t operator()(const DescriptorKey& k) const noexcept { return static_cast<std::size_t>(k.hash()); }
  };
  std::filesystem::path directory_;
  bool keep_in_memory_ = true;
  mutable std::mutex mutex_;
  std::unordered_map<DescriptorKey, std::shared_ptr<const PackedDescriptors>, KeyHash> memory_;
  CacheStats stats_;
};

/// Serialises one packed image (a cache entry) with its key: the bytes of a
/// cache file. Exposed for tests and tools.
std::string encode_cache_entry(const DescriptorKey& key, const PackedDescriptors& image);

/// Parses a cache file's bytes; returns nullptr when they are damaged, of
/// another format version or for another key.
std::shared_ptr<const PackedDescriptors> decode_cache_entry(const std::string& bytes, const DescriptorKey& key);

}  // namespace centrist::codebook
