// Training an SVM whose Gram matrix cannot fit fails with a ResourceError
// naming the matrix, before allocating it (not with std::bad_alloc or an
// out-of-memory kill). Measured in a child process under a real RLIMIT_AS.
#include <sys/resource.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "classifiers/hik_svm.hpp"
#include "classifiers/kernel_svm.hpp"
#include "core/errors.hpp"
#include "core/random.hpp"
#include "support/test_support.hpp"

namespace centrist::classifiers {
namespace {

std::uint64_t vm_size_bytes() {
  std::ifstream in("/proc/self/status");
  std::string word;
  while (in >> word) {
    if (word == "VmSize:") {
      std::uint64_t kb = 0;
      in >> kb;
      return kb * 1024;
    }
  }
  return 0;
}

// n samples, 8 positive features, 3 classes: a 9000 x 9000 float Gram matrix
// is 309 MiB (under the default 1 GiB cache_mb, so the whole matrix is asked for).
void make_data(int n, RowMatrixXf& X, std::vector<int>& labels) {
  core::Rng rng(3);
  X.resize(n, 8);
  labels.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    labels[static_cast<std::size_t>(i)] = i % 3;
    for (int j = 0; j < 8; ++j) X(i, j) = static_cast<float>(rng.next() % 1000) / 1000.0f + (j == i % 3 ? 1.0f : 0.0f);
  }
}

void expect_resource_error(Classifier& c, const RowMatrixXf& X, const std::vector<int>& labels, const char* name) {
  try {
    c.train(X, labels, 3);
    FAIL() << name << ": trained although the Gram matrix cannot fit";
  } catch (const ResourceError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("9000 x 9000"), std::string::npos) << m;
    EXPECT_NE(m.find("kernel matrix"), std::string::npos) << m;
    EXPECT_EQ(e.bytes_needed(), 9000ull * 9000ull * 4ull);
    EXPECT_LT(e.bytes_available(), e.bytes_needed());
  } catch (const std::bad_alloc&) {
    FAIL() << name << ": std::bad_alloc instead of a ResourceError";
  }
}

TEST(SvmMemoryLimitChild, GramMatrixBeyondRlimitAsIsAResourceError) {
  if (!std::getenv("CENTRIST_MEMORY_CHILD")) GTEST_SKIP() << "runs only as the child of SvmMemoryLimit.RlimitAs";
  RowMatrixXf X;
  std::vector<int> labels;
  make_data(9000, X, labels);
  const std::uint64_t limit_bytes = vm_size_bytes() + (160ull << 20);  // 160 MiB of headroom
  rlimit limit{static_cast<rlim_t>(limit_bytes), static_cast<rlim_t>(limit_bytes)};
  ASSERT_EQ(::setrlimit(RLIMIT_AS, &limit), 0);
  HikSvm hik;
  expect_resource_error(hik, X, labels, "HikSvm");
  KernelSvm rbf;
  expect_resource_error(rbf, X, labels, "KernelSvm");
}

TEST(SvmMemoryLimit, RlimitAs) {
#ifdef CENTRIST_UNDER_ASAN
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: RLIMIT_AS cannot be tested under it";
#else
  std::string output;
  const int code = testing::run_own_test_in_child("SvmMemoryLimitChild.GramMatrixBeyondRlimitAsIsAResourceError", "CENTRIST_MEMORY_CHILD=1", &output);
  EXPECT_EQ(code, 0) << output;
  EXPECT_NE(output.find("[  PASSED  ] 1 test"), std::string::npos) << output;
#endif
}

}  // namespace
}  // namespace centrist::classifiers
