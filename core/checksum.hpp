// CRC-32 (IEEE 802.3, the checksum of zlib, PNG and gzip) of the byte
// ranges that centrist's files guard: model and codebook files, feature
// files, descriptor-cache entries. zlib's table-driven implementation runs
// at several GB/s, so checking a 25 MB model costs milliseconds.
//
//   std::uint32_t c = crc32(head.data(), head.size());
//   c = crc32(body.data(), body.size(), c);        // continued over a second range
#pragma once

#include <cstddef>
#include <cstdint>

namespace centrist::core {

/// The CRC-32 of n bytes at data, continuing `crc` (0 to start).
std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc = 0) noexcept;

}  // namespace centrist::core
