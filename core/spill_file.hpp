// An anonymous scratch file for data that would not fit in memory (the
// descriptors of a large dataset, feature rows being encoded): created with
// mkstemp in a folder and unlinked at once, so it never shows in the folder
// and disappears when it is closed or the process dies, even by a crash.
//
//   SpillFile f(std::filesystem::temp_directory_path());
//   const std::uint64_t at = f.append(bytes.data(), bytes.size());
//   f.read(at, back.data(), back.size());
//
// append is not thread-safe (callers serialise it); read is (pread) and
// may run concurrently with other reads. Cost: page-cache speed; the kernel
// writes to disk only under memory pressure.
#pragma once

#include <cstdint>
#include <filesystem>

namespace centrist::core {

class SpillFile {
 public:
  /// @throws InputError naming `directory` when the file cannot be created.
  explicit SpillFile(const std::filesystem::path& directory);
  SpillFile(const SpillFile&) = delete;
  SpillFile& operator=(const SpillFile&) = delete;
  ~SpillFile();

  /// Writes `size` bytes at the end; returns their offset.
  /// @throws InputError naming the folder when the disk is full or the write fails.
  std::uint64_t append(const void* data, std::uint64_t size);
  /// Reads `size` bytes at `offset`.
  /// @throws InputError when they are not all there.
  void read(std::uint64_t offset, void* data, std::uint64_t size) const;
  std::uint64_t size() const noexcept { return size_; }
  const std::filesystem::path& directory() const noexcept { return directory_; }

 private:
  std::filesystem::path directory_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

}  // namespace centrist::core
