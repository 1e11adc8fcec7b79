// Packing values into bytes for core::Collective's gather and broadcast,
// and reading them back in the same order. Plain native-endian copies: the
// ranks of one job run the same program on machines of one architecture.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "core/image_input.hpp"

namespace centrist::core {

class ByteWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    raw(&value, sizeof value);
  }
  template <class T>
  void put_vector(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(values.size());
    raw(values.data(), values.size() * sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    raw(s.data(), s.size());
  }
  void raw(const void* data, std::size_t n) {
    const auto* p = static_cast<const std::byte*>(data);
    bytes_.insert(bytes_.end(), p, p + n);
  }
  const std::vector<std::byte>& bytes() const noexcept { return bytes_; }

 private:
  std::vector<std::byte> bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(std::span<const std::byte> bytes) : bytes_(bytes) {}
  template <class T>
  T get() {
    T value;
    raw(&value, sizeof value);
    return value;
  }
  template <class T>
  std::vector<T> get_vector() {
    std::vector<T> values(get<std::uint64_t>());
    raw(values.data(), values.size() * sizeof(T));
    return values;
  }
  std::string get_string() {
    std::string s(get<std::uint64_t>(), '\0');
    raw(s.data(), s.size());
    return s;
  }
  void raw(void* out, std::size_t n) {
    const std::span<const std::byte> from = view(n);
    if (n != 0) std::memcpy(out, from.data(), n);
  }
  /// The next n bytes where they are (no copy).
  std::span<const std::byte> view(std::size_t n) {
    if (n > bytes_.size() - at_) throw std::logic_error("ByteReader: a rank's message is shorter than its contents");
    const std::span<const std::byte> out = bytes_.subspan(at_, n);
    at_ += n;
    return out;
  }

 private:
  std::span<const std::byte> bytes_;
  std::size_t at_ = 0;
};

/// Image failures with their indices moved by `offset` (a shard's first file).
inline void put_failures(ByteWriter& w, const std::vector<ImageFailure>& failures, std::size_t offset) {
  w.put<std::uint64_t>(failures.size());
  for (const auto& f : failures) {
    w.put<std::uint64_t>(f.index + offset);
    w.put_string(f.message);
    w.put_string(f.problem);
  }
}

/// Appends failures written by put_failures to `out`.
inline void get_failures(ByteReader& r, std::vector<ImageFailure>& out) {
  const auto n = r.get<std::uint64_t>();
  for (std::uint64_t i = 0; i < n; ++i) {
    ImageFailure f;
    f.index = r.get<std::uint64_t>();
    f.message = r.get_string();
    f.problem = r.get_string();
    out.push_back(std::move(f));
  }
}

}  // namespace centrist::core
