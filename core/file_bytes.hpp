// Reading a whole input file (or its first bytes) with the library's one
// error policy: a missing file, a folder, an unreadable file and a read error
// each throw InputError naming the file and the problem, so every command
// reports bad input the same way.
//
//   std::vector<unsigned char> jpeg = read_file_bytes("beach.jpg", "an image");
//   std::string text = read_file_text("labels.txt", "a labels file");
//
// Cost: one read of the file (at most `limit` bytes when limit > 0).
// Memory: the bytes read.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/large_pages.hpp"

namespace centrist::core {

/// The bytes of `file`; `kind` names what the file should be ("an image"),
/// for the error on a folder. limit > 0 reads at most that many bytes.
/// @throws InputError when the file is missing, a folder, unreadable or
///         fails while being read.
std::vector<unsigned char> read_file_bytes(const std::filesystem::path& file, std::string_view kind,
                                           std::size_t limit = 0);

/// The same bytes as a string (for parsers of text and of binary formats
/// that read from a std::string).
std::string read_file_text(const std::filesystem::path& file, std::string_view kind, std::size_t limit = 0);
/// The whole file into huge pages (large_pages.hpp): for model files, read
/// once and parsed.
LargeVector<char> read_file_large(const std::filesystem::path& file, std::string_view kind);

}  // namespace centrist::core
