// The one checked file container for every trained object (codebooks, PCA
// bases, classifiers, whole models), after FLANN's IndexHeader: a fixed
// header that is verified before a single byte of the Boost.Serialization
// archive is parsed.
//
//   offset size  field
//   0      8     magic "CENTRIST"
//   8      4     container format version (uint32 LE), kFormatVersion
//   12     16    kind, NUL-padded ASCII ("codebook", "pact", "model", ...)
//   28     16    library version that wrote it, NUL-padded ("0.1.0")
//   44     1     archive: 0 binary, 1 text, 2 xml
//   45     3     reserved (zero)
//   48     8     payload size in bytes (uint64 LE)
//   56     4     CRC-32 of the payload (uint32 LE)
//   60     4     CRC-32 of bytes 0..59
//   64     ...   payload: a Boost archive of the object
//
// A truncated, bit-flipped, foreign or newer file is rejected with a
// ModelFileError naming the file and the problem; each archived type also
// carries its own BOOST_CLASS_VERSION.
//
//   save_object("words.cnt", "codebook", codebook);                // atomic
//   auto codebook = load_object<Codebook>("words.cnt", "codebook");
//
// Objects archive their fields with boost::serialization::make_nvp so that
// the xml archive works too.
#pragma once

#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <string_view>

#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/archive/text_iarchive.hpp>
#include <boost/archive/text_oarchive.hpp>
#include <boost/archive/xml_iarchive.hpp>
#include <boost/archive/xml_oarchive.hpp>
#include <boost/serialization/nvp.hpp>

#include "core/errors.hpp"
#include "core/large_pages.hpp"

namespace centrist::core {

inline constexpr std::uint32_t kFormatVersion = 1;
inline constexpr std::size_t kHeaderSize = 64;

enum class ArchiveFormat : std::uint8_t { binary = 0, text = 1, xml = 2 };
std::string to_string(ArchiveFormat format);
/// @throws std::invalid_argument for a name other than binary, text, xml.
ArchiveFormat archive_format_from_string(std::string_view name);

struct FileHeader {
  std::uint32_t format_version = 0;
  std::string kind;
  std::string library_version;
  ArchiveFormat archive = ArchiveFormat::binary;
  std::uint64_t payload_size = 0;
  std::uint32_t payload_crc = 0;
};

/// The library version written into headers (the project version).
std::string library_version();

/// Header + payload as one buffer.
std::string pack_model_file(std::string_view kind, ArchiveFormat archive, std::string_view payload);

/// Checks header and payload of a whole file's bytes; returns the header and
/// sets `payload` to the archive bytes. `expected_kind` empty accepts any.
/// @throws ModelFileError naming `file` on any mismatch.
FileHeader unpack_model_file(std::string_view bytes, const std::filesystem::path& file,
                             std::string_view expected_kind, std::string_view& payload);

/// Reads a file fully. @throws ModelFileError when it cannot be read.
std::string read_whole_file(const std::filesystem::path& file);
/// The same into huge pages (core/large_pages.hpp): how models are loaded.
LargeVector<char> read_model_bytes(const std::filesystem::path& file);

/// Header of a file, checked (including the payload CRC), without parsing
/// the payload: what `centrist model info` shows first.
FileHeader read_model_header(const std::filesystem::path& file);

/// Writes `object` atomically under `kind`.
template <typename T>
void save_object(const std::filesystem::path& file, std::string_view kind, const T& object,
                 ArchiveFormat archive = ArchiveFormat::binary);

/// Loads an object written by save_object with the same kind.
/// @throws ModelFileError naming the file on any problem.
template <typename T>
T load_object(const std::filesystem::path& file, std::string_view kind);

/// The archive bytes of an object (no header): for byte-identity tests.
template <typename T>
std::string serialize_to_string(const T& object, ArchiveFormat archive = ArchiveFormat::binary);

template <typename T>
T deserialize_from_string(std::string_view payload, ArchiveFormat archive);

void write_model_file(const std::filesystem::path& file, const std::string& bytes);

// ---- implementation ------------------------------------------------------

template <typename T>
std::string serialize_to_string(const T& object, ArchiveFormat archive) {
  std::ostringstream out(std::ios::binary);
  {
    switch (archive) {
      case ArchiveFormat::binary: {
        boost::archive::binary_oarchive ar(out);
        ar << boost::serialization::make_nvp("object", object);
        break;
      }
      case ArchiveFormat::text: {
        boost::archive::text_oarchive ar(out);
        ar << boost::serialization::make_nvp("object", object);
        break;
      }
      case ArchiveFormat::xml: {
        boost::archive::xml_oarchive ar(out);
        ar << boost::serialization::make_nvp("object", object);
        break;
      }
    }
  }
  return std::move(out).str();
}

namespace detail {
// Reads a byte range in place (Boost archives read from a stream): a
// model's payload is tens of MB, so it is not copied into a string stream.
class ViewBuffer : public std::streambuf {
 public:
  explicit ViewBuffer(std::string_view bytes) {
    char* begin = const_cast<char*>(bytes.data());
    setg(begin, begin, begin + bytes.size());
  }
};
}  // namespace detail

template <typename T>
T deserialize_from_string(std::string_view payload, ArchiveFormat archive) {
  detail::ViewBuffer buffer(payload);
  std::istream in(&buffer);
  T object{};
  switch (archive) {
    case ArchiveFormat::binary: {
      boost::archive::binary_iarchive ar(in);
      ar >> boost::serialization::make_nvp("object", object);
      break;
    }
    case ArchiveFormat::text: {
      boost::archive::text_iarchive ar(in);
      ar >> boost::serialization::make_nvp("object", object);
      break;
    }
    case ArchiveFormat::xml: {
      boost::archive::xml_iarchive ar(in);
      ar >> boost::serialization::make_nvp("object", object);
      break;
    }
  }
  return object;
}

template <typename T>
void save_object(const std::filesystem::path& file, std::string_view kind, const T& object, ArchiveFormat archive) {
  write_model_file(file, pack_model_file(kind, archive, serialize_to_string(object, archive)));
}

template <typename T>
T load_object(const std::filesystem::path& file, std::string_view kind) {
  const std::string bytes = read_whole_file(file);
  std::string_view payload;
  const FileHeader header = unpack_model_file(bytes, file, kind, payload);
  try {
    return deserialize_from_string<T>(payload, header.archive);
  } catch (const ModelFileError&) {
    throw;
  } catch (const std::exception& e) {
    // The CRC matched, so this is a file from an incompatible writer (or a
    // class version this build does not know), not random damage.
    throw ModelFileError(file, std::string("cannot decode the ") + std::string(kind) + " (" + e.what() + ")");
  }
}

}  // namespace centrist::core

/// Explicit instantiations of `Type::serialize(Archive&, unsigned)` for the
/// archives of every ArchiveFormat, both ways, in the .cpp file that
/// defines it (so that the template body stays out of the header).
#define CENTRIST_INSTANTIATE_SERIALIZE(Type)                                      \
  template void Type::serialize(boost::archive::binary_oarchive&, unsigned int); \
  template void Type::serialize(boost::archive::binary_iarchive&, unsigned int); \
  template void Type::serialize(boost::archive::text_oarchive&, unsigned int);   \
  template void Type::serialize(boost::archive::text_iarchive&, unsigned int);   \
  template void Type::serialize(boost::archive::xml_oarchive&, unsigned int);    \
  template void Type::serialize(boost::archive::xml_iarchive&, unsigned int);
