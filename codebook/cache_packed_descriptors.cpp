#include "codebook/cache_packed_descriptors.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/census_transform.hpp"

namespace centrist::codebook {
namespace {

cv::Point grid_centre(const PackedImageInfo& info, int r, int c) {
  const int half = info.patch_size / 2;
  return {core::kCensusBorder + c * info.step + half, core::kCensusBorder + r * info.step + half};
}

void check_info(const PackedImageInfo& info) {
  if (info.image_width <= 0 || info.image_height <= 0 || info.grid_cols <= 0 || info.grid_rows <= 0 ||
      info.patch_size < 2 || info.patch_size * info.patch_size > PackedDescriptors::kMaxPatchPixels ||
      info.step < 0 || (info.step == 0 && info.grid_cols * info.grid_rows > 1) ||
      info.patch_count != static_cast<std::size_t>(info.grid_cols) * static_cast<std::size_t>(info.grid_rows)) {
    throw std::invalid_argument("PackedDescriptors: inconsistent image geometry");
  }
}

}  // namespace

void PackedDescriptors::append(const core::DenseDescriptors& d) {
  const std::size_t n = d.count();
  if (n == 0) throw std::invalid_argument("PackedDescriptors::append: descriptors without patches");
  if (d.histograms.size() != n * core::kCentristBins || d.variances.size() != n ||
      n != static_cast<std::size_t>(d.grid_cols) * static_cast<std::size_t>(d.grid_rows)) {
    throw std::invalid_argument("PackedDescriptors::append: histograms, centres and variances disagree in size");
  }
  if (d.patch_size * d.patch_size > kMaxPatchPixels) {
    throw std::invalid_argument("PackedDescriptors::append: " + std::to_string(d.patch_size) + "x" +
                                std::to_string(d.patch_size) + " patches exceed the 256 pixels a count can hold");
  }
  PackedImageInfo info;
  info.image_width = d.image_width;
  info.image_height = d.image_height;
  info.grid_cols = d.grid_cols;
  info.grid_rows = d.grid_rows;
  info.patch_size = d.patch_size;
  if (d.grid_cols > 1) {
    info.step = d.centres[1].x - d.centres[0].x;
  } else if (d.grid_rows > 1) {
    info.step = d.centres[static_cast<std::size_t>(d.grid_cols)].y - d.centres[0].y;
  }
  info.first_patch = patch_count();
  info.patch_count = n;
  info.first_entry = entries_.size();
  check_info(info);
  for (int r = 0; r < d.grid_rows; ++r) {
    for (int c = 0; c < d.grid_cols; ++c) {
      if (d.centres[static_cast<std::size_t>(r) * static_cast<std::size_t>(d.grid_cols) + static_cast<std::size_t>(c)] !=
          grid_centre(info, r, c)) {
        throw std::invalid_argument("PackedDescriptors::append: patch centres are not the dense grid of " +
                                    std::to_string(d.patch_size) + "x" + std::to_string(d.patch_size) +
                                    " patches every " + std::to_string(info.step) + " px");
      }
    }
  }
  // Strong guarantee: build the new pieces aside, then commit.
  const std::size_t old_patches = nnz_minus_one_.size();
  const std::size_t old_entries = entries_.size();
  try {
    const auto pixels = static_cast<unsigned>(d.patch_size * d.patch_size);
    // Branch-free: the pattern of empty bins is too irregular for the branch
    // predictor, and exact reservations keep the store from growing by
    // copies (packing was a fifth of `centrist train`'s CPU time before).
    std::size_t total_nnz = 0;
    for (std::size_t p = 0; p < n * core::kCentristBins; ++p) total_nnz += d.histograms[p] != 0;
    entries_.reserve(old_entries + total_nnz);
    nnz_minus_one_.reserve(old_patches + n);
    std::uint16_t packed[core::kCentristBins];
    for (std::size_t p = 0; p < n; ++p) {
      const std::uint16_t* row = d.row(p);
      unsigned nnz = 0;
      unsigned total = 0;
      unsigned largest = 0;
      for (int b = 0; b < core::kCentristBins; ++b) {
        const unsigned v = row[b];
        packed[nnz] = static_cast<std::uint16_t>(static_cast<unsigned>(b) | ((v - 1) << 8));
        nnz += v != 0;
        total += v;
        largest = std::max(largest, v);
      }
      if (largest > 256) throw std::invalid_argument("PackedDescriptors::append: count above 256 in a patch");
      if (total != pixels) {
        throw std::invalid_argument("PackedDescriptors::append: patch " + std::to_string(p) + " holds " +
                                    std::to_string(total) + " counts, expected " + std::to_string(pixels));
      }
      entries_.insert(entries_.end(), packed, packed + nnz);
      nnz_minus_one_.push_back(static_cast<std::uint8_t>(nnz - 1));
    }
    variances_.insert(variances_.end(), d.variances.begin(), d.variances.end());
    info.entry_count = entries_.size() - old_entries;
    images_.push_back(info);
  } catch (...) {
    nnz_minus_one_.resize(old_patches);
    entries_.resize(old_entries);
    variances_.resize(old_patches);
    throw;
  }
}

void PackedDescriptors::append(const PackedDescriptors& other) {
  const std::size_t patch_base = patch_count();
  const std::size_t entry_base = entries_.size();
  images_.reserve(images_.size() + other.images_.size());
  for (PackedImageInfo info : other.images_) {
    info.first_patch += patch_base;
    info.first_entry += entry_base;
    images_.push_back(info);
  }
  nnz_minus_one_.insert(nnz_minus_one_.end(), other.nnz_minus_one_.begin(), other.nnz_minus_one_.end());
  entries_.insert(entries_.end(), other.entries_.begin(), other.entries_.end());
  variances_.insert(variances_.end(), other.variances_.begin(), other.variances_.end());
}

void PackedDescriptors::reserve(std::size_t images, std::size_t patches, std::size_t entries) {
  images_.reserve(images);
  nnz_minus_one_.reserve(patches);
  variances_.reserve(patches);
  entries_.reserve(entries);
}

const PackedImageInfo& PackedDescriptors::image(std::size_t i) const {
  if (i >= images_.size()) {
    throw std::out_of_range("PackedDescriptors: image " + std::to_string(i) + " of " + std::to_string(images_.size()));
  }
  return images_[i];
}

void PackedDescriptors::unpack_geometry(std::size_t image_index, core::DenseDescriptors& out) const {
  const PackedImageInfo& info = image(image_index);
  out.image_width = info.image_width;
  out.image_height = info.image_height;
  out.grid_cols = info.grid_cols;
  out.grid_rows = info.grid_rows;
  out.patch_size = info.patch_size;
  const std::size_t n = info.patch_count;
  out.histograms.clear();
  out.centres.resize(n);
  for (int r = 0; r < info.grid_rows; ++r)
    for (int c = 0; c < info.grid_cols; ++c)
      out.centres[static_cast<std::size_t>(r) * static_cast<std::size_t>(info.grid_cols) + static_cast<std::size_t>(c)] =
          grid_centre(info, r, c);
  const auto v_begin = variances_.begin() + static_cast<std::ptrdiff_t>(info.first_patch);
  out.variances.assign(v_begin, v_begin + static_cast<std::ptrdiff_t>(n));
}

void PackedDescriptors::unpack(std::size_t image_index, core::DenseDescriptors& out) const {
  unpack_geometry(image_index, out);
  const PackedImageInfo& info = image(image_index);
  const std::size_t n = info.patch_count;
  out.histograms.assign(n * core::kCentristBins, 0);
  const std::uint16_t* e = entries_.data() + info.first_entry;
  const std::uint8_t* nnz = nnz_minus_one_.data() + info.first_patch;
  std::uint16_t* row = out.histograms.data();
  for (std::size_t p = 0; p < n; ++p, row += core::kCentristBins) {
    const unsigned k = nnz[p] + 1u;
    for (unsigned j = 0; j < k; ++j) row[e[j] & 0xFFu] = static_cast<std::uint16_t>((e[j] >> 8) + 1u);
    e += k;
  }
}

core::DenseDescriptors PackedDescriptors::unpack(std::size_t image_index) const {
  core::DenseDescriptors d;
  unpack(image_index, d);
  return d;
}

std::size_t PackedDescriptors::memory_bytes() const noexcept {
  return images_.capacity() * sizeof(PackedImageInfo) + nnz_minus_one_.capacity() +
         entries_.capacity() * sizeof(std::uint16_t) + variances_.capacity() * sizeof(float);
}

void PackedDescriptors::shrink_to_fit() {
  images_.shrink_to_fit();
  nnz_minus_one_.shrink_to_fit();
  entries_.shrink_to_fit();
  variances_.shrink_to_fit();
}

PackedDescriptors PackedDescriptors::from_parts(std::vector<PackedImageInfo> images,
                                                std::vector<std::uint8_t> nnz_minus_one,
                                                core::LargeVector<std::uint16_t> entries, std::vector<float> variances) {
  if (nnz_minus_one.size() != variances.size()) {
    throw std::invalid_argument("PackedDescriptors::from_parts: patch arrays disagree in size");
  }
  std::size_t patch = 0;
  std::size_t entry = 0;
  for (const PackedImageInfo& info : images) {
    check_info(info);
    if (info.first_patch != patch || info.first_entry != entry || patch + info.patch_count > nnz_minus_one.size()) {
      throw std::invalid_argument("PackedDescriptors::from_parts: image offsets are not contiguous");
    }
    std::size_t entries_of_image = 0;
    for (std::size_t p = patch; p < patch + info.patch_count; ++p) entries_of_image += nnz_minus_one[p] + 1u;
    if (entries_of_image != info.entry_count || entry + entries_of_image > entries.size()) {
      throw std::invalid_argument("PackedDescriptors::from_parts: entry counts disagree");
    }
    // Bins of one patch must be strictly increasing and counts must sum to
    // the patch area, so that a damaged buffer is never unpacked.
    const std::uint16_t* e = entries.data() + entry;
    const unsigned pixels = static_cast<unsigned>(info.patch_size * info.patch_size);
    for (std::size_t p = patch; p < patch + info.patch_count; ++p) {
      const unsigned k = nnz_minus_one[p] + 1u;
      unsigned total = 0;
      int last_bin = -1;
      for (unsigned j = 0; j < k; ++j) {
        const int bin = e[j] & 0xFF;
        if (bin <= last_bin) throw std::invalid_argument("PackedDescriptors::from_parts: bins out of order");
        last_bin = bin;
        total += (e[j] >> 8) + 1u;
      }
      if (total != pixels) throw std::invalid_argument("PackedDescriptors::from_parts: patch counts do not sum to its area");
      e += k;
    }
    patch += info.patch_count;
    entry += entries_of_image;
  }
  if (patch != nnz_minus_one.size() || entry != entries.size()) {
    throw std::invalid_argument("PackedDescriptors::from_parts: trailing patches or entries");
  }
  PackedDescriptors set;
  set.images_ = std::move(images);
  set.nnz_minus_one_ = std::move(nnz_minus_one);
  set.entries_ = std::move(entries);
  set.variances_ = std::move(variances);
  return set;
}

}  // namespace centrist::codebook
