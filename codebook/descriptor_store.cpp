#include "codebook/descriptor_store.hpp"

#include <stdexcept>
#include <string>

#include <tbb/parallel_for.h>


namespace centrist::codebook {
namespace {

// The byte counts of one image's three arrays in its record.
struct RecordSizes {
  std::uint64_t nnz, entries, variances;
  std::uint64_t total() const { return nnz + entries + variances; }
};

RecordSizes record_sizes(const PackedImageInfo& info) {
  return {info.patch_count, info.entry_count * sizeof(std::uint16_t), info.patch_count * sizeof(float)};
}

}  // namespace

std::uint64_t packed_image_bytes(const PackedImageInfo& info) noexcept {
  return info.patch_count * (1 + sizeof(float)) + info.entry_count * sizeof(std::uint16_t);
}

DescriptorStore::DescriptorStore(std::uint64_t memory_budget, std::filesystem::path spill_directory)
    : budget_(memory_budget), directory_(std::move(spill_directory)) {}

// Moves what is in memory to a new spill file.
void DescriptorStore::spill_locked() {
  file_ = std::make_unique<core::SpillFile>(directory_);
  PackedDescriptors held = std::move(memory_);
  memory_ = PackedDescriptors();
  memory_bytes_ = 0;
  write_locked(held);
}

void DescriptorStore::write_locked(const PackedDescriptors& images) {
  for (const PackedImageInfo& info : images.images()) {
    const RecordSizes sizes = record_sizes(info);
    Record record{info, file_->size()};
    record.info.first_patch = record.info.first_entry = 0;
    file_->append(images.nnz_minus_one().data() + info.first_patch, sizes.nnz);
    file_->append(images.entries().data() + info.first_entry, sizes.entries);
    file_->append(images.variances().data() + info.first_patch, sizes.variances);
    records_.push_back(record);
  }
}

std::size_t DescriptorStore::append(const PackedDescriptors& images) {
  std::lock_guard lock(*mutex_);
  const std::size_t first = memory_.image_count() + records_.size();
  if (!file_) {
    std::uint64_t incoming = 0;
    for (const PackedImageInfo& info : images.images()) incoming += packed_image_bytes(info);
    if (budget_ != kUnlimited && memory_bytes_ + incoming > budget_) {
      spill_locked();
    } else {
      memory_bytes_ += incoming;
    }
  }
  if (file_) {
    write_locked(images);
  } else {
    memory_.append(images);
  }
  for (std::size_t k = 0; k < images.image_count(); ++k) order_.push_back(first + k);
  return first;
}

void DescriptorStore::select(const std::vector<std::size_t>& slots) {
  const std::size_t appended = memory_.image_count() + records_.size();
  for (std::size_t s : slots) {
    if (s >= appended) {
      throw std::out_of_range("DescriptorStore::select: slot " + std::to_string(s) + " of " +
                              std::to_string(appended));
    }
  }
  order_ = slots;
}

const PackedImageInfo& DescriptorStore::image(std::size_t i) const {
  const std::size_t slot = order_.at(i);
  return file_ ? records_.at(slot).info : memory_.image(slot);
}

PackedDescriptors DescriptorStore::read_batch(const std::vector<std::size_t>& physical) const {
  std::vector<PackedImageInfo> infos(physical.size());
  std::size_t patches = 0, entries = 0;
  for (std::size_t k = 0; k < physical.size(); ++k) {
    infos[k] = records_[physical[k]].info;
    infos[k].first_patch = patches;
    infos[k].first_entry = entries;
    patches += infos[k].patch_count;
    entries += infos[k].entry_count;
  }
  std::vector<std::uint8_t> nnz(patches);
  core::LargeVector<std::uint16_t> bins(entries);
  std::vector<float> variances(patches);
  tbb::parallel_for(std::size_t{0}, physical.size(), [&](std::size_t k) {
    const PackedImageInfo& info = infos[k];
    const RecordSizes sizes = record_sizes(info);
    const std::uint64_t at = records_[physical[k]].offset;
    file_->read(at, nnz.data() + info.first_patch, sizes.nnz);
    file_->read(at + sizes.nnz, bins.data() + info.first_entry, sizes.entries);
    file_->read(at + sizes.nnz + sizes.entries, variances.data() + info.first_patch, sizes.variances);
  });
  return PackedDescriptors::from_parts(std::move(infos), std::move(nnz), std::move(bins), std::move(variances));
}

void DescriptorStore::for_each_batch(const std::vector<std::size_t>& images, std::uint64_t batch_bytes,
                                     const BatchFn& fn) const {
  std::vector<std::size_t> slots;
  slots.reserve(images.size());
  for (std::size_t i : images) slots.push_back(order_.at(i));
  if (!file_) {
    if (!slots.empty()) fn(memory_, slots, 0);
    return;
  }
  std::vector<std::size_t> batch, rows;
  std::uint64_t bytes = 0;
  std::size_t first = 0;
  auto flush = [&] {
    rows.resize(batch.size());
    for (std::size_t k = 0; k < rows.size(); ++k) rows[k] = k;
    fn(read_batch(batch), rows, first);
    first += batch.size();
    batch.clear();
    bytes = 0;
  };
  for (std::size_t slot : slots) {
    const std::uint64_t b = packed_image_bytes(records_[slot].info);
    if (!batch.empty() && bytes + b > batch_bytes) flush();
    batch.push_back(slot);
    bytes += b;
  }
  if (!batch.empty()) flush();
}

PackedDescriptors DescriptorStore::load(const std::vector<std::size_t>& images) const {
  std::vector<std::size_t> slots;
  slots.reserve(images.size());
  for (std::size_t i : images) slots.push_back(order_.at(i));
  if (file_) return read_batch(slots);
  PackedDescriptors out;
  core::DenseDescriptors scratch;
  for (std::size_t s : slots) {
    memory_.unpack(s, scratch);
    out.append(scratch);
  }
  return out;
}

}  // namespace centrist::codebook
