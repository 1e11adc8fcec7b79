// Error types thrown at the library boundaries. Every message names the file
// (or the function) and the problem, so the CLI can print it as it is.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace centrist {

/// An input file (image, dataset folder) that cannot be used.
class InputError : public std::runtime_error {
 public:
  InputError(const std::filesystem::path& file, const std::string& problem)
      : std::runtime_error(file.string() + ": " + problem), file_(file) {}
  const std::filesystem::path& file() const noexcept { return file_; }

 private:
  std::filesystem::path file_;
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

/// Thrown from a progress callback when the user interrupted the job
/// (SIGINT/SIGTERM). Long computations propagate it untouched.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("interrupted") {}
};

}  // namespace centrist
