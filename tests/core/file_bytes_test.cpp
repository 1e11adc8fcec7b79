#include "core/file_bytes.hpp"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "support/test_support.hpp"

namespace centrist::core {
namespace {

std::string problem_of(const std::filesystem::path& file) {
  try {
    (void)read_file_bytes(file, "an image");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file);
    return e.problem();
  }
  return "no error";
}

TEST(FileBytes, ReadsWholeFilesAndPrefixes) {
  const testing::ScratchDir dir("file_bytes");
  const std::string text = "0123456789abcdef";
  std::ofstream(dir / "f.bin", std::ios::binary) << text;
  const auto bytes = read_file_bytes(dir / "f.bin", "an image");
  EXPECT_EQ(std::string(bytes.begin(), bytes.end()), text);
  EXPECT_EQ(read_file_text(dir / "f.bin", "a labels file"), text);
  EXPECT_EQ(read_file_text(dir / "f.bin", "a labels file", 4), "0123");
  EXPECT_EQ(read_file_text(dir / "f.bin", "a labels file", 100), text);  // limit beyond the end
  std::ofstream(dir / "empty.bin", std::ios::binary).flush();
  EXPECT_TRUE(read_file_bytes(dir / "empty.bin", "an image").empty());
}

TEST(FileBytes, BadFilesNameTheProblem) {
  const testing::ScratchDir dir("file_bytes_bad");
  EXPECT_EQ(problem_of(dir / "missing.jpg"), "no such file");
  EXPECT_EQ(problem_of(dir.path()), "is a directory, not an image");
}

}  // namespace
}  // namespace centrist::core
