// Writing output files so that an interrupted or failed job never leaves a
// half-written file: the content goes to a temporary file in the same
// folder, which is renamed over the target only once it is complete.
//
//   write_file_atomically("model.cnt", [&](std::ostream& out) { out << bytes; });
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace centrist::core {

/// Calls `write` on a temporary file beside `target`, flushes it to disk and
/// renames it to `target`. On any failure (including an exception from
/// `write`) the temporary file is removed and `target` is left as it was.
/// @throws InputError naming `target` when the folder is missing, read-only
///         or full; rethrows whatever `write` throws.
void write_file_atomically(const std::filesystem::path& target,
                           const std::function<void(std::ostream&)>& write);

/// Same for a ready buffer.
void write_file_atomically(const std::filesystem::path& target, std::string_view bytes);

}  // namespace centrist::core
