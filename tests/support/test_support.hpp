// Shared helpers for the test suites: generated images, the 15-scene path,
// scratch folders.
#pragma once

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "core/spatial_pyramid.hpp"

// Defined when AddressSanitizer is on (GCC and clang spell it differently):
// it reserves terabytes of address space, so RLIMIT_AS tests cannot run.
#if defined(__SANITIZE_ADDRESS__)
#define CENTRIST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CENTRIST_UNDER_ASAN 1
#endif
#endif

namespace centrist::testing {

/// tests/data in the source tree: files written by older versions (tests/data/README.md).
std::filesystem::path test_data_dir();

/// The 15-scene folder (CENTRIST_SCENE15 env var, else the CMake default),
/// or nullopt when it is absent.
std::optional<std::filesystem::path> scene15_dir();

/// Skips the current test with a clear message when 15-scene is absent.
#define CENTRIST_REQUIRE_SCENE15(var)                                                       \
  const auto var##_opt = ::centrist::testing::scene15_dir();                                \
  if (!var##_opt) GTEST_SKIP() << "15-scene dataset not found (set CENTRIST_SCENE15 or "    \
                                  "place it at ../shared/datasets/scene15); skipping";       \
  const std::filesystem::path var = *var##_opt

/// Uniform random 8-bit image.
cv::Mat1b random_image(int rows, int cols, std::uint64_t seed);

/// Random image with few grey levels (many ties).
cv::Mat1b random_levels_image(int rows, int cols, int levels, std::uint64_t seed);

/// Synthetic scene of class `kind` (0: horizontal stripes, 1: vertical
/// stripes, 2: blobs, 3: smooth gradient, 4: checkerboard...), varied by seed.
cv::Mat1b synthetic_scene(int kind, int rows, int cols, std::uint64_t seed);

/// Indices of the blocks containing `p`, ascending, by testing every
/// block's rectangle: the plain reference for pyramid lookups.
std::vector<int> blocks_containing(const std::vector<core::PyramidBlock>& blocks, cv::Point p);

/// Writes a small class-per-folder dataset of synthetic scenes (PNG files)
/// under `root`: `classes` classes, `per_class` images each.
void write_synthetic_dataset(const std::filesystem::path& root, int classes, int per_class,
                             int rows = 96, int cols = 112, std::uint64_t seed = 7);

/// A fresh empty folder under the build tree's temporary area, removed at
/// destruction.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const noexcept { return path_; }
  std::filesystem::path operator/(const std::string& child) const { return path_ / child; }

 private:
  std::filesystem::path path_;
};

/// Runs one test of the running test program (`Suite.Name`) in a child
/// process with `env` ("NAME=value ...") set, so that the child can apply a
/// resource limit (e.g. RLIMIT_AS) that must not touch this process. Returns
/// the child's exit status and captures its output.
int run_own_test_in_child(const std::string& test_name, const std::string& env, std::string* output);

/// Path of the built `centrist` executable.
std::filesystem::path centrist_executable();

/// `path` in double quotes, for a shell command line.
std::string quote(const std::filesystem::path& path);

/// `centrist [subcommand] <args...>` as one shell command line: the built
/// program, then the subcommand (if not empty) and the arguments joined by
/// spaces (quote paths with quote()).
std::string centrist_command(std::string_view subcommand, std::initializer_list<std::string> args);

/// Runs a shell command, returns its exit status and captures stdout+stderr.
int run_command(const std::string& command, std::string* output = nullptr);

}  // namespace centrist::testing
