#include "core/file_bytes.hpp"

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>

#include "core/errors.hpp"

namespace centrist::core {
namespace {

template <class Bytes>
Bytes read_as(const std::filesystem::path& file, std::string_view kind, std::size_t limit) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw InputError(file, "no such file");
  if (std::filesystem::is_directory(file, ec)) throw InputError(file, "is a directory, not " + std::string(kind));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "cannot open for reading (permission denied?)");
  // A regular file is read in one call of its size; anything else (a pipe)
  // as it comes.
  const std::uintmax_t size = std::filesystem::is_regular_file(file, ec) ? std::filesystem::file_size(file, ec) : 0;
  Bytes bytes;
  if (limit > 0 || (!ec && size > 0)) {
    bytes.resize(limit > 0 ? limit : static_cast<std::size_t>(size));
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    bytes.resize(static_cast<std::size_t>(in.gcount()));
  } else {
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (in.bad()) throw InputError(file, "read error");
  return bytes;
}

}  // namespace

std::vector<unsigned char> read_file_bytes(const std::filesystem::path& file, std::string_view kind,
                                           std::size_t limit) {
  return read_as<std::vector<unsigned char>>(file, kind, limit);
}

LargeVector<char> read_file_large(const std::filesystem::path& file, std::string_view kind) {
  return read_as<LargeVector<char>>(file, kind, 0);
}

std::string read_file_text(const std::filesystem::path& file, std::string_view kind, std::size_t limit) {
  return read_as<std::string>(file, kind, limit);
}

}  // namespace centrist::core
