#include "codebook/descriptor_cache.hpp"

#include <bit>
#include <cstdio>
#include <cstring>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "core/atomic_file.hpp"
#include "core/checksum.hpp"
#include "core/errors.hpp"
#include "core/file_bytes.hpp"
#include "core/image.hpp"

namespace centrist::codebook {
namespace fs = std::filesystem;

namespace {

// Cache files are written little-endian; on the (little-endian) hosts we
// build for, arrays are copied as they are.
static_assert(std::endian::native == std::endian::little, "descriptor cache files assume a little-endian host");

constexpr char kMagic[8] = {'C', 'N', 'T', 'R', 'D', 'E', 'S', 'C'};
constexpr std::uint32_t kCacheFormatVersion = 1;

template <typename T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

template <typename Vector>
void put_array(std::string& out, const Vector& v) {
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(typename Vector::value_type));
}

// Bounds-checked reader over a byte buffer: every read says whether it fit.
class Reader {
 public:
  explicit Reader(const std::string& bytes, std::size_t end) : bytes_(bytes), end_(end) {}
  template <typename T>
  bool get(T& value) {
    if (end_ - pos_ < sizeof(T)) return false;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  template <typename T, typename Allocator>
  bool get_array(std::vector<T, Allocator>& v, std::uint64_t n) {
    if (n > (end_ - pos_) / sizeof(T)) return false;
    v.resize(static_cast<std::size_t>(n));
    if (n > 0) std::memcpy(v.data(), bytes_.data() + pos_, static_cast<std::size_t>(n) * sizeof(T));
    pos_ += static_cast<std::size_t>(n) * sizeof(T);
    return true;
  }
  bool get_string(std::string& s, std::uint32_t n) {
    if (end_ - pos_ < n) return false;
    s.assign(bytes_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  bool at_end() const noexcept { return pos_ == end_; }

 private:
  const std::string& bytes_;
  std::size_t end_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string DescriptorKey::to_string() const {
  std::ostringstream s;
  s << "path=" << path << "\nsize=" << file_size << "\nmtime_ns=" << mtime_ns << "\npatch=" << params.patch_size
    << "\nstep=" << params.step << "\nworking_resolution=" << resolution.side
    << "\ndescriptor_version=" << descriptor_version << "\n";
  return std::move(s).str();
}

std::uint64_t DescriptorKey::hash() const {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : to_string()) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

DescriptorKey descriptor_key(const fs::path& file, const core::DenseParams& params,
                             const core::WorkingResolution& resolution) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(file, ec).lexically_normal();
  if (ec) throw InputError(file, "cannot resolve path (" + ec.message() + ")");
  const fs::file_status status = fs::status(absolute, ec);
  if (ec || !fs::exists(status)) throw InputError(file, "no such file");
  if (fs::is_directory(status)) throw InputError(file, "is a directory, not an image");
  DescriptorKey key;
  key.path = absolute.string();
  key.file_size = fs::file_size(absolute, ec);
  if (ec) throw InputError(file, "cannot read file size (" + ec.message() + ")");
  const fs::file_time_type mtime = fs::last_write_time(absolute, ec);
  if (ec) throw InputError(file, "cannot read modification time (" + ec.message() + ")");
  key.mtime_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(mtime.time_since_epoch()).count();
  key.params = params;
  key.resolution = resolution;
  return key;
}

std::string encode_cache_entry(const DescriptorKey& key, const PackedDescriptors& image) {
  if (image.image_count() != 1) throw std::invalid_argument("encode_cache_entry: a cache entry holds one image");
  const PackedImageInfo& info = image.image(0);
  const std::string key_text = key.to_string();
  std::string out;
  out.reserve(64 + key_text.size() + image.patch_count() * 5 + image.entry_count() * 2);
  out.append(kMagic, sizeof kMagic);
  put<std::uint32_t>(out, kCacheFormatVersion);
  put<std::uint32_t>(out, static_cast<std::uint32_t>(key_text.size()));
  out += key_text;
  for (const int v : {info.image_width, info.image_height, info.grid_cols, info.grid_rows, info.patch_size, info.step}) {
    put<std::int32_t>(out, v);
  }
  put<std::uint64_t>(out, image.patch_count());
  put<std::uint64_t>(out, image.entry_count());
  put_array(out, image.nnz_minus_one());
  put_array(out, image.entries());
  put_array(out, image.variances());
  put<std::uint32_t>(out, core::crc32(out.data(), out.size()));
  return out;
}

std::shared_ptr<const PackedDescriptors> decode_cache_entry(const std::string& bytes, const DescriptorKey& key) {
  if (bytes.size() < sizeof kMagic + 12 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) return nullptr;
  std::uint32_t stored_crc = 0;
  std::memcpy(&stored_crc, bytes.data() + bytes.size() - 4, 4);
  if (core::crc32(bytes.data(), bytes.size() - 4) != stored_crc) return nullptr;
  Reader in(bytes, bytes.size() - 4);
  std::string skip;
  std::uint32_t version = 0, key_length = 0;
  if (!in.get_string(skip, sizeof kMagic) || !in.get(version) || version != kCacheFormatVersion ||
      !in.get(key_length)) {
    return nullptr;
  }
  std::string key_text;
  if (!in.get_string(key_text, key_length) || key_text != key.to_string()) return nullptr;
  PackedImageInfo info;
  std::int32_t geometry[6];
  for (auto& g : geometry)
    if (!in.get(g)) return nullptr;
  info.image_width = geometry[0];
  info.image_height = geometry[1];
  info.grid_cols = geometry[2];
  info.grid_rows = geometry[3];
  info.patch_size = geometry[4];
  info.step = geometry[5];
  std::uint64_t patches = 0, entries = 0;
  if (!in.get(patches) || !in.get(entries)) return nullptr;
  info.patch_count = static_cast<std::size_t>(patches);
  info.entry_count = static_cast<std::size_t>(entries);
  std::vector<std::uint8_t> nnz;
  core::LargeVector<std::uint16_t> entry_data;
  std::vector<float> variances;
  if (!in.get_array(nnz, patches) || !in.get_array(entry_data, entries) || !in.get_array(variances, patches) ||
      !in.at_end()) {
    return nullptr;
  }
  try {
    return std::make_shared<const PackedDescriptors>(PackedDescriptors::from_parts(
        {info}, std::move(nnz), std::move(entry_data), std::move(variances)));
  } catch (const std::invalid_argument&) {
    return nullptr;  // consistent CRC but impossible content: a foreign writer
  }
}

DescriptorCache::DescriptorCache(fs::path directory, bool keep_in_memory)
    : directory_(std::move(directory)), keep_in_memory_(keep_in_memory) {
  if (directory_.empty()) return;
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (!fs::is_directory(directory_, ec)) throw InputError(directory_, "cannot create the descriptor cache folder");
}

fs::path DescriptorCache::file_for(const DescriptorKey& key) const {
  char name[32];
  std::snprintf(name, sizeof name, "%016llx.cdesc", static_cast<unsigned long long>(key.hash()));
  return directory_ / name;
}

// One describe() call's bookkeeping, per input file.
struct DescriptorCache::Lookup {
  std::vector<DescriptorKey> keys;
  std::vector<std::shared_ptr<const PackedDescriptors>> found;
  std::vector<std::optional<core::ImageFailure>> failed;
  std::vector<std::size_t> misses;  // files with a key but no memory entry
  std::vector<char> from_disk, written;
  std::size_t memory_hits = 0;
  explicit Lookup(std::size_t n) : keys(n), found(n), failed(n), from_disk(n, 0), written(n, 0) {}
};

namespace {

bool read_cache_file(const fs::path& file, const DescriptorKey& key, std::shared_ptr<const PackedDescriptors>& out) {
  std::error_code ec;
  if (file.empty() || !fs::is_regular_file(file, ec)) return false;  // not described before
  std::string bytes;
  try {
    bytes = core::read_file_text(file, "a descriptor cache entry");
  } catch (const InputError&) {
    return false;  // an unreadable entry is a miss: the image is described again
  }
  out = decode_cache_entry(bytes, key);
  return out != nullptr;
}

}  // namespace

DescribedSet DescriptorCache::describe(const std::vector<fs::path>& files, const core::ImageParams& image,
                                       const core::DenseParams& params, Progress& progress) {
  params.validate();
  image.validate();
  Lookup look(files.size());
  // Keys first: a file that cannot even be examined is a failure like an unreadable one.
  const std::vector<core::ImageFailure> unkeyed = core::for_each_input(files.size(), "examining images", [&](std::size_t i) {
    look.keys[i] = descriptor_key(files[i], params, image.resolution);
  });
  for (const auto& f : unkeyed) look.failed[f.index] = f;
  find_in_memory(look);
  const std::vector<core::ImageFailure> unreadable = core::for_each_input(look.misses.size(), "describing images", [&](std::size_t m) {
    const std::size_t i = look.misses[m];
    const fs::path cache_file = directory_.empty() ? fs::path() : file_for(look.keys[i]);
    if (read_cache_file(cache_file, look.keys[i], look.found[i])) {
      look.from_disk[i] = 1;
      return;
    }
    auto packed = std::make_shared<PackedDescriptors>();
    packed->append(core::dense_centrist(core::read_image(files[i], image), params));
    look.found[i] = packed;
    if (!cache_file.empty()) {
      try {
        core::write_file_atomically(cache_file, encode_cache_entry(look.keys[i], *packed));
        look.written[i] = 1;
      } catch (const InputError&) {
        // A read-only or full cache folder only costs speed.
      }
    }
  }, progress);
  for (core::ImageFailure f : unreadable) {
    f.index = look.misses[f.index];
    look.failed[f.index] = std::move(f);
  }
  return assemble(look);
}

void DescriptorCache::find_in_memory(Lookup& look) const {
  std::lock_guard lock(mutex_);
  for (std::size_t i = 0; i < look.keys.size(); ++i) {
    if (look.failed[i]) continue;
    const auto it = memory_.find(look.keys[i]);
    if (it != memory_.end()) {
      look.found[i] = it->second;
      ++look.memory_hits;
    } else {
      look.misses.push_back(i);
    }
  }
}

DescribedSet DescriptorCache::assemble(Lookup& look) {
  DescribedSet set;
  std::size_t patches = 0, entries = 0, images = 0;
  for (const auto& p : look.found) {
    if (!p) continue;
    ++images;
    patches += p->patch_count();
    entries += p->entry_count();
  }
  set.descriptors.reserve(images, patches, entries);
  set.file_index.reserve(images);
  CacheStats delta;
  delta.memory_hits = look.memory_hits;
  for (std::size_t i = 0; i < look.found.size(); ++i) {
    if (look.found[i]) {
      set.descriptors.append(*look.found[i]);
      set.file_index.push_back(i);
    } else {
      set.failures.push_back(std::move(*look.failed[i]));
      ++delta.failures;
    }
    delta.disk_hits += static_cast<std::size_t>(look.from_disk[i]);
    delta.disk_writes += static_cast<std::size_t>(look.written[i]);
  }
  for (const std::size_t m : look.misses) delta.computed += (look.found[m] && !look.from_disk[m]) ? 1 : 0;

  std::lock_guard lock(mutex_);
  if (keep_in_memory_) {
    for (std::size_t m : look.misses) {
      if (look.found[m]) memory_.emplace(look.keys[m], look.found[m]);
    }
  }
  stats_.memory_hits += delta.memory_hits;
  stats_.disk_hits += delta.disk_hits;
  stats_.computed += delta.computed;
  stats_.disk_writes += delta.disk_writes;
  stats_.failures += delta.failures;
  return set;
}

CacheStats DescriptorCache::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

void DescriptorCache::reset_stats() {
  std::lock_guard lock(mutex_);
  stats_ = {};
}

std::size_t DescriptorCache::memory_entries() const {
  std::lock_guard lock(mutex_);
  return memory_.size();
}

void DescriptorCache::clear_memory() {
  std::lock_guard lock(mutex_);
  memory_.clear();
}

}  // namespace centrist::codebook
