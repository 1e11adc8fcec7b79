// Error types thrown at the library boundaries. Every message names the file
// (or the function) and the problem, so the CLI can print it as it is.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace centrist {

/// An input file (image, dataset folder) that cannot be used.
class InputError : public std::runtime_error {
 public:
  InputError(const std::filesystem::path& file, const std::string& problem)
      : std::runtime_error(file.string() + ": " + problem), file_(file), problem_(problem) {}
  const std::filesystem::path& file() const noexcept { return file_; }
  /// The message without the file name.
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::filesystem::path file_;
  std::string problem_;
};

/// A model/codebook file that is truncated, corrupt, of another kind or
/// version, or that does not fit what it is loaded for.
class ModelFileError : public std::runtime_error {
 public:
  ModelFileError(const std::filesystem::path& file, const std::string& problem)
      : std::runtime_error(file.string() + ": " + problem), file_(file) {}
  const std::filesystem::path& file() const noexcept { return file_; }

 private:
  std::filesystem::path file_;
};

/// A request that would exceed the memory this process can still get (see
/// core/memory.hpp): thrown before allocating, instead of being OOM-killed.
class ResourceError : public std::runtime_error {
 public:
  ResourceError(const std::string& what, std::uint64_t bytes_needed, std::uint64_t bytes_available)
      : std::runtime_error(what), needed_(bytes_needed), available_(bytes_available) {}
  std::uint64_t bytes_needed() const noexcept { return needed_; }
  std::uint64_t bytes_available() const noexcept { return available_; }

 private:
  std::uint64_t needed_;
  std::uint64_t available_;
};

/// Thrown from a progress callback when the user interrupted the job
/// (SIGINT/SIGTERM). Long computations propagate it untouched.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("interrupted") {}
};

}  // namespace centrist
