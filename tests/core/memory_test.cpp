// core/memory.hpp: the byte estimate, the check before a large allocation,
// and the RLIMIT_AS bound (measured in a child process with a real limit).
#include "core/memory.hpp"

#include <sys/resource.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "support/test_support.hpp"

namespace centrist::core {
namespace {

std::uint64_t proc_kb(const char* file, const std::string& key) {
  std::ifstream in(file);
  std::string word;
  while (in >> word) {
    if (word == key + ":") {
      std::uint64_t kb = 0;
      in >> kb;
      return kb * 1024;
    }
  }
  return 0;
}

TEST(Memory, MatrixBytesIsExactAndSaturates) {
  EXPECT_EQ(matrix_bytes(1500, 1500, 4), 9'000'000u);
  EXPECT_EQ(matrix_bytes(0, 1'000'000, 4), 0u);
  EXPECT_EQ(matrix_bytes(1ull << 40, 1ull << 40, 4), kUnknownMemory);  // 2^82 does not fit
  EXPECT_EQ(matrix_bytes(1ull << 31, 1ull << 31, 4), kUnknownMemory);  // exactly 2^64 overflows
  EXPECT_EQ(matrix_bytes(1ull << 30, 1ull << 30, 8), 1ull << 63);
}

TEST(Memory, RequireMemoryThrowsOnlyAboveTheAvailableBytes) {
  EXPECT_NO_THROW(require_memory("test matrix", 100, 100, 4, 40'000));  // exactly fits
  try {
    require_memory("HikSvm: HIK kernel matrix", 100, 100, 4, 39'999);
    FAIL() << "one byte short was accepted";
  } catch (const ResourceError& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.bytes_needed(), 40'000u);
    EXPECT_EQ(e.bytes_available(), 39'999u);
    EXPECT_NE(m.find("HikSvm: HIK kernel matrix"), std::string::npos) << m;
    EXPECT_NE(m.find("100 x 100"), std::string::npos) << m;
    EXPECT_NE(m.find("40000 bytes"), std::string::npos) << m;
    EXPECT_NE(m.find("39999 bytes"), std::string::npos) << m;
  }
  // A ResourceError is a runtime_error: the CLI prints it and exits 1.
  EXPECT_THROW(require_memory("x", 1ull << 40, 1ull << 40, 4, 1ull << 62), std::runtime_error);
}

TEST(Memory, FormatBytes) {
  EXPECT_EQ(format_bytes(512), "512 B");
  EXPECT_EQ(format_bytes(1536), "1.50 KiB");
  EXPECT_EQ(format_bytes(3ull << 30), "3.00 GiB");
  EXPECT_EQ(format_bytes(kUnknownMemory), "unlimited");
}

TEST(Memory, AvailableIsPositiveAndAtMostMemAvailable) {
  const std::uint64_t available = available_memory_bytes();
  EXPECT_GT(available, 0u);
  const std::uint64_t mem_available = proc_kb("/proc/meminfo", "MemAvailable");
  if (mem_available == 0) GTEST_SKIP() << "no MemAvailable in /proc/meminfo";
  // MemAvailable moves between the two reads: allow 5% of it.
  EXPECT_LE(available, mem_available + mem_available / 20);
}

TEST(Memory, ParseMemorySize) {
  EXPECT_EQ(parse_memory_size("4096"), 4096u);
  EXPECT_EQ(parse_memory_size("1500M"), 1500ull << 20);
  EXPECT_EQ(parse_memory_size("6G"), 6ull << 30);
  EXPECT_EQ(parse_memory_size("6g"), 6ull << 30);
  EXPECT_EQ(parse_memory_size("512MiB"), 512ull << 20);
  EXPECT_EQ(parse_memory_size("1.5G"), 3ull << 29);
  EXPECT_EQ(parse_memory_size("2TB"), 2ull << 40);
  for (const char* bad : {"", "G", "-1G", "0", "12Q", "1e30T", "101%"}) {
    EXPECT_THROW(parse_memory_size(bad), std::invalid_argument) << bad;
  }
  try {
    parse_memory_size("12Q");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'12Q'"), std::string::npos) << e.what();
  }
  const std::uint64_t machine = machine_memory_bytes();
  if (machine != kUnknownMemory) {
    EXPECT_EQ(parse_memory_size("50%"), machine / 2);
    EXPECT_EQ(default_memory_limit(), static_cast<std::uint64_t>(static_cast<double>(machine) * kDefaultMemoryShare));
  }
}

// Runs in a child process (re-executed by the test below with the variable
// set): a real RLIMIT_AS must bound the estimate, and a request above it must
// be refused before any allocation.
TEST(MemoryLimitChild, AddressSpaceLimitBoundsTheEstimate) {
  if (!std::getenv("CENTRIST_MEMORY_CHILD")) GTEST_SKIP() << "runs only as the child of MemoryLimit.RlimitAs";
  const std::uint64_t vm = proc_kb("/proc/self/status", "VmSize");
  ASSERT_GT(vm, 0u);
  const std::uint64_t headroom = 64ull << 20;
  rlimit limit{static_cast<rlim_t>(vm + headroom), static_cast<rlim_t>(vm + headroom)};
  ASSERT_EQ(::setrlimit(RLIMIT_AS, &limit), 0);
  const std::uint64_t available = available_memory_bytes();
  EXPECT_LE(available, headroom + (1u << 20));  // VmSize moves by a few pages between the reads
  EXPECT_GT(available, headroom / 2);
  EXPECT_THROW(require_memory("child matrix", 8192, 8192, 4), ResourceError);  // 256 MiB
  EXPECT_NO_THROW(require_memory("child matrix", 1024, 1024, 4));               // 4 MiB
}

TEST(MemoryLimit, RlimitAs) {
#ifdef CENTRIST_UNDER_ASAN
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: RLIMIT_AS cannot be tested under it";
#else
  std::string output;
  const int code = testing::run_own_test_in_child("MemoryLimitChild.AddressSpaceLimitBoundsTheEstimate", "CENTRIST_MEMORY_CHILD=1", &output);
  EXPECT_EQ(code, 0) << output;
  EXPECT_NE(output.find("[  PASSED  ] 1 test"), std::string::npos) << output;
#endif
}

}  // namespace
}  // namespace centrist::core
