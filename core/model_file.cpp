#include "core/model_file.hpp"

#include <array>
#include <cstring>

#include "centrist_version.hpp"
#include "core/atomic_file.hpp"
#include "core/checksum.hpp"
#include "core/enum_names.hpp"
#include "core/file_bytes.hpp"

namespace centrist::core {
namespace {

constexpr char kMagic[8] = {'C', 'E', 'N', 'T', 'R', 'I', 'S', 'T'};

template <typename U>
void put_le(std::string& out, std::size_t offset, U value) {
  for (std::size_t i = 0; i < sizeof(U); ++i) out[offset + i] = static_cast<char>((value >> (8 * i)) & 0xFF);
}

template <typename U>
U get_le(std::string_view in, std::size_t offset) {
  U value = 0;
  for (std::size_t i = 0; i < sizeof(U); ++i) {
    value |= static_cast<U>(static_cast<unsigned char>(in[offset + i])) << (8 * i);
  }
  return value;
}

void put_text(std::string& out, std::size_t offset, std::string_view text) {
  std::memcpy(out.data() + offset, text.data(), std::min<std::size_t>(text.size(), 15));
}

std::string get_text(std::string_view in, std::size_t offset) {
  std::string s(in.data() + offset, 16);
  s.resize(std::strlen(s.c_str()));
  return s;
}

}  // namespace

std::string library_version() { return CENTRIST_VERSION_STRING; }

CENTRIST_ENUM_NAMES(ArchiveFormat, archive_format_from_string, "archive format",
                    {ArchiveFormat::binary, "binary"}, {ArchiveFormat::text, "text"}, {ArchiveFormat::xml, "xml"})

std::string pack_model_file(std::string_view kind, ArchiveFormat archive, std::string_view payload) {
  if (kind.empty() || kind.size() > 15) throw std::invalid_argument("pack_model_file: kind must be 1..15 characters");
  std::string out(kHeaderSize, '\0');
  std::memcpy(out.data(), kMagic, sizeof kMagic);
  put_le<std::uint32_t>(out, 8, kFormatVersion);
  put_text(out, 12, kind);
  put_text(out, 28, library_version());
  out[44] = static_cast<char>(archive);
  put_le<std::uint64_t>(out, 48, payload.size());
  put_le<std::uint32_t>(out, 56, crc32(payload.data(), payload.size()));
  put_le<std::uint32_t>(out, 60, crc32(out.data(), 60));
  out.append(payload);
  return out;
}

FileHeader unpack_model_file(std::string_view bytes, const std::filesystem::path& file,
                             std::string_view expected_kind, std::string_view& payload) {
  if (bytes.empty()) throw ModelFileError(file, "empty file (0 bytes)");
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw ModelFileError(file, "not a centrist file (bad magic number)");
  }
  if (bytes.size() < kHeaderSize) throw ModelFileError(file, "truncated file (incomplete header)");
  if (get_le<std::uint32_t>(bytes, 60) != crc32(bytes.data(), 60)) {
    throw ModelFileError(file, "corrupt header (checksum mismatch)");
  }
  FileHeader h;
  h.format_version = get_le<std::uint32_t>(bytes, 8);
  h.kind = get_text(bytes, 12);
  h.library_version = get_text(bytes, 28);
  const auto archive = static_cast<unsigned char>(bytes[44]);
  h.payload_size = get_le<std::uint64_t>(bytes, 48);
  h.payload_crc = get_le<std::uint32_t>(bytes, 56);
  if (h.format_version > kFormatVersion) {
    throw ModelFileError(file, "written by a newer centrist (file format " + std::to_string(h.format_version) +
                                   ", this build reads up to " + std::to_string(kFormatVersion) + ", library " +
                                   h.library_version + ")");
  }
  if (h.format_version == 0) throw ModelFileError(file, "invalid file format version 0");
  if (!expected_kind.empty() && h.kind != expected_kind) {
    throw ModelFileError(file, "is a '" + h.kind + "' file, expected a '" + std::string(expected_kind) + "' file");
  }
  if (archive > 2) throw ModelFileError(file, "unknown archive type " + std::to_string(archive));
  h.archive = static_cast<ArchiveFormat>(archive);
  const std::uint64_t available = bytes.size() - kHeaderSize;
  if (h.payload_size > available) {
    throw ModelFileError(file, "truncated file (" + std::to_string(available) + " of " +
                                   std::to_string(h.payload_size) + " payload bytes)");
  }
  if (h.payload_size < available) throw ModelFileError(file, "trailing bytes after the payload");
  if (crc32(bytes.data() + kHeaderSize, h.payload_size) != h.payload_crc) {
    throw ModelFileError(file, "corrupt file (payload checksum mismatch)");
  }
  payload = std::string_view(bytes.data() + kHeaderSize, h.payload_size);
  return h;
}

namespace {

// A model file that cannot be read is a ModelFileError (the model files'
// error type), with the problem InputError named.
template <class Read>
auto read_model_file_as(const std::filesystem::path& file, Read read) {
  try {
    return read(file, "a model file");
  } catch (const InputError& e) {
    throw ModelFileError(file, e.problem());
  }
}

}  // namespace

std::string read_whole_file(const std::filesystem::path& file) {
  return read_model_file_as(file, [](const auto& f, std::string_view kind) { return read_file_text(f, kind); });
}

LargeVector<char> read_model_bytes(const std::filesystem::path& file) {
  return read_model_file_as(file, [](const auto& f, std::string_view kind) { return read_file_large(f, kind); });
}

FileHeader read_model_header(const std::filesystem::path& file) {
  const std::string bytes = read_whole_file(file);
  std::string_view payload;
  return unpack_model_file(bytes, file, {}, payload);
}

void write_model_file(const std::filesystem::path& file, const std::string& bytes) {
  write_file_atomically(file, bytes);
}

}  // namespace centrist::core
