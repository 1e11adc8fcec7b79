#include "support/test_support.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/random.hpp"

namespace centrist::testing {

std::vector<int> blocks_containing(const std::vector<core::PyramidBlock>& blocks, cv::Point p) {
  std::vector<int> out;
  for (std::size_t b = 0; b < blocks.size(); ++b)
    if (blocks[b].rect.contains(p)) out.push_back(static_cast<int>(b));
  return out;
}
namespace fs = std::filesystem;

fs::path test_data_dir() { return CENTRIST_TEST_DATA_DIR; }

std::optional<fs::path> scene15_dir() {
  fs::path dir = CENTRIST_SCENE15_DIR;
  if (const char* env = std::getenv("CENTRIST_SCENE15"); env && *env) dir = env;
  std::error_code ec;
  if (fs::is_directory(dir / "MITcoast", ec)) return dir;
  return std::nullopt;
}

cv::Mat1b random_image(int rows, int cols, std::uint64_t seed) {
  core::Rng rng(seed);
  cv::Mat1b m(rows, cols);
  for (auto& p : m) p = static_cast<unsigned char>(rng.below(256));
  return m;
}

cv::Mat1b random_levels_image(int rows, int cols, int levels, std::uint64_t seed) {
  core::Rng rng(seed);
  cv::Mat1b m(rows, cols);
  for (auto& p : m) p = static_cast<unsigned char>(rng.below(static_cast<std::uint64_t>(levels)) * (255 / std::max(1, levels - 1)));
  return m;
}

cv::Mat1b synthetic_scene(int kind, int rows, int cols, std::uint64_t seed) {
  core::Rng rng(seed);
  cv::Mat1f f(rows, cols, 0.0f);
  const double phase = rng.uniform() * 6.283;
  const double period = 6.0 + rng.uniform() * 6.0;
  switch (kind % 5) {
    case 0:  // horizontal stripes
      for (int y = 0; y < rows; ++y)
        for (int x = 0; x < cols; ++x) f(y, x) = static_cast<float>(127 + 100 * std::sin(y * 6.283 / period + phase));
      break;
    case 1:  // vertical stripes
      for (int y = 0; y < rows; ++y)
        for (int x = 0; x < cols; ++x) f(y, x) = static_cast<float>(127 + 100 * std::sin(x * 6.283 / period + phase));
      break;
    case 2:  // blobs
      f = 40.0f;
      for (int i = 0; i < 12; ++i) {
        // Drawn one statement each: the order of a call's arguments is up to
        // the compiler (GCC and clang differ), and the images must not be.
        // Radius, then row, then column: the order GCC gave when the
        // recorded test data (tests/data) was made.
        const int radius = 4 + static_cast<int>(rng.below(10));
        const int y = static_cast<int>(rng.below(static_cast<std::uint64_t>(rows)));
        const int x = static_cast<int>(rng.below(static_cast<std::uint64_t>(cols)));
        cv::circle(f, cv::Point(x, y), radius, cv::Scalar(200), cv::FILLED);
      }
      break;
    case 3:  // smooth diagonal gradient with mild texture
      for (int y = 0; y < rows; ++y)
        for (int x = 0; x < cols; ++x)
          f(y, x) = static_cast<float>(255.0 * (x + y) / (rows + cols) + 10 * std::sin(x * 0.3 + phase));
      break;
    default:  // checkerboard
      for (int y = 0; y < rows; ++y)
        for (int x = 0; x < cols; ++x)
          f(y, x) = (((static_cast<int>(x / period) + static_cast<int>(y / period)) & 1) != 0) ? 210.0f : 45.0f;
      break;
  }
  cv::Mat1f noise(rows, cols);
  for (auto& p : noise) p = static_cast<float>((rng.uniform() - 0.5) * 30.0);
  f += noise;
  cv::Mat1b out;
  f.convertTo(out, CV_8U);
  return out;
}

void write_synthetic_dataset(const fs::path& root, int classes, int per_class, int rows, int cols,
                             std::uint64_t seed) {
  for (int c = 0; c < classes; ++c) {
    const fs::path dir = root / ("class" + std::to_string(c));
    fs::create_directories(dir);
    for (int i = 0; i < per_class; ++i) {
      const cv::Mat1b img = synthetic_scene(c, rows, cols, core::derive_seed(seed, static_cast<std::uint64_t>(c * 1000 + i)));
      char name[32];
      std::snprintf(name, sizeof name, "img_%04d.png", i);
      cv::imwrite((dir / name).string(), img);
    }
  }
}

ScratchDir::ScratchDir(const std::string& name) {
  path_ = fs::path(CENTRIST_BINARY_DIR) / "test-scratch" / (name + "-" + std::to_string(::getpid()));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

fs::path centrist_executable() { return fs::path(CENTRIST_BINARY_DIR) / "tools" / "centrist"; }

int run_own_test_in_child(const std::string& test_name, const std::string& env, std::string* output) {
  // Built with += only (GCC 12 warns falsely on chains of + on strings).
  std::string command = env;
  command += ' ';
  command += quote(fs::read_symlink("/proc/self/exe"));
  command += " --gtest_filter=";
  command += test_name;
  return run_command(command, output);
}

std::string quote(const fs::path& path) {
  std::string s = "\"";
  s += path.string();
  s += '"';
  return s;
}

// Built with += only: GCC 12 warns falsely on chains of string literals and
// temporaries.
std::string centrist_command(std::string_view subcommand, std::initializer_list<std::string> args) {
  std::string s = quote(centrist_executable());
  if (!subcommand.empty()) {
    s += ' ';
    s += subcommand;
  }
  for (const auto& a : args) {
    s += ' ';
    s += a;
  }
  return s;
}

int run_command(const std::string& command, std::string* output) {
  const std::string full = command + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buffer{};
  std::string captured;
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) captured.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  if (output) *output = captured;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace centrist::testing
