#include "core/clock.hpp"

#include <string>

#include <gtest/gtest.h>

namespace centrist::core {
namespace {

TEST(Clock, UtcTimestampIsIso8601) {
  const std::string t = utc_timestamp();
  ASSERT_EQ(t.size(), 20u) << t;
  EXPECT_EQ(t[4], '-');
  EXPECT_EQ(t[10], 'T');
  EXPECT_EQ(t.back(), 'Z');
}

TEST(Clock, SecondsSinceIsNonNegativeAndGrows) {
  const auto start = std::chrono::steady_clock::now() - std::chrono::milliseconds(20);
  EXPECT_GE(seconds_since(start), 0.02);
}

}  // namespace
}  // namespace centrist::core
