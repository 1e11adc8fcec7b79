// The packed descriptors of a dataset in bounded memory: kept in memory up
// to a byte budget, and beyond it moved to an unnamed temporary file that is
// read back in batches. Every pass over the images (the codebook's patch
// sample, the encoding) asks for batches, so the whole dataset is never
// resident, whatever its size.
//
//   DescriptorStore store(256 << 20, std::filesystem::temp_directory_path());
//   tbb::parallel_for(..., [&](std::size_t i) { slot[i] = store.append(packed_image(i)); });
//   store.select(slots_in_dataset_order);             // logical image j = slot j
//   store.for_each_batch(train, 64 << 20, [&](const PackedDescriptors& set,
//                                             const std::vector<std::size_t>& rows, std::size_t first) {
//     // set.unpack(rows[k]) is image train[first + k]
//   });
//
// Results do not depend on where the images are: a batch holds exactly the
// bytes that were appended, and consumers work image by image. In memory the
// whole set is one batch (no copy).
//
// On disk: a core::SpillFile in the spill folder (unlinked at once, so it
// disappears with the store or the process, even after a crash); only the geometry (PackedImageInfo, ~80 bytes per image) and the
// file offsets stay in memory. Layout of an image's record: its
// nnz_minus_one bytes, its uint16 entries, its float variances, native byte
// order (the file never outlives the process).
// Cost: an append on disk is one pwrite under a mutex (page cache speed); a
// batch is one pread per image in parallel plus the check of
// PackedDescriptors::from_parts (O(entries)). Memory: up to the budget in
// memory, then one batch (at most batch_bytes, or one image) per call.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <vector>

#include "codebook/cache_packed_descriptors.hpp"
#include "core/spill_file.hpp"

namespace centrist::codebook {

/// Bytes one image takes in a PackedDescriptors (and in a spill file).
std::uint64_t packed_image_bytes(const PackedImageInfo& info) noexcept;

class DescriptorStore {
 public:
  /// Called with a batch: set.unpack(rows[k]) gives image images[first + k].
  using BatchFn = std::function<void(const PackedDescriptors& set, const std::vector<std::size_t>& rows,
                                     std::size_t first)>;
  static constexpr std::uint64_t kUnlimited = std::numeric_limits<std::uint64_t>::max();

  /// Everything in memory.
  DescriptorStore() = default;
  /// In memory up to `memory_budget` bytes of descriptors; beyond, every image
  /// goes to a temporary file in `spill_directory`.
  DescriptorStore(std::uint64_t memory_budget, std::filesystem::path spill_directory);

  /// Appends the images of `images` (thread-safe); returns the slot of the
  /// first. Slots number the images in the order of the appends.
  /// @throws InputError naming the spill folder when the file cannot be
  ///         created or written (disk full).
  std::size_t append(const PackedDescriptors& images);
  /// From now on, image j is the one in slot slots[j] (the others are no
  /// longer reachable). Call it once the appends are done.
  /// @throws std::out_of_range for a slot that was never appended.
  void select(const std::vector<std::size_t>& slots);

  std::size_t image_count() const noexcept { return order_.size(); }
  bool empty() const noexcept { return order_.empty(); }
  bool on_disk() const noexcept { return file_ != nullptr; }
  /// Geometry of image i (first_patch / first_entry refer to its batch, not to the store).
  /// @throws std::out_of_range
  const PackedImageInfo& image(std::size_t i) const;
  /// Descriptor bytes held in memory, and written to the file.
  std::uint64_t memory_bytes() const noexcept { return memory_bytes_; }
  std::uint64_t disk_bytes() const noexcept { return file_ ? file_->size() : 0; }

  /// Calls fn on consecutive batches of `images` (indices < image_count(),
  /// any order, repeats allowed), each batch at most batch_bytes of
  /// descriptors (or one image); in memory, one call with every image.
  /// Calls are sequential, in the order of `images`.
  /// @throws std::out_of_range; InputError when the file cannot be read.
  void for_each_batch(const std::vector<std::size_t>& images, std::uint64_t batch_bytes, const BatchFn& fn) const;
  /// The images `images` as one set (a copy, in this order).
  PackedDescriptors load(const std::vector<std::size_t>& images) const;

 private:
  struct Record {
    PackedImageInfo info;
    std::uint64_t offset = 0;
  };
  void spill_locked();
  void write_locked(const PackedDescriptors& images);
  PackedDescriptors read_batch(const std::vector<std::size_t>& physical) const;

  std::uint64_t budget_ = kUnlimited;
  std::filesystem::path directory_;
  std::unique_ptr<std::mutex> mutex_ = std::make_unique<std::mutex>();
  PackedDescriptors memory_;          ///< in memory: every appended image
  std::uint64_t memory_bytes_ = 0;    ///< packed_image_bytes of memory_'s images
  std::vector<Record> records_;       ///< on disk: every appended image
  std::vector<std::size_t> order_;    ///< logical image -> slot
  std::unique_ptr<core::SpillFile> file_;  ///< null while in memory
};

}  // namespace centrist::codebook
