#include "core/checksum.hpp"

#include <algorithm>
#include <limits>

#include <zlib.h>

namespace centrist::core {

std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc) noexcept {
  const auto* bytes = static_cast<const Bytef*>(data);
  uLong c = crc;
  // zlib takes a uInt length: long ranges go in chunks.
  while (n > 0) {
    const std::size_t chunk = std::min<std::size_t>(n, std::numeric_limits<uInt>::max());
    c = ::crc32(c, bytes, static_cast<uInt>(chunk));
    bytes += chunk;
    n -= chunk;
  }
  return static_cast<std::uint32_t>(c);
}

}  // namespace centrist::core
