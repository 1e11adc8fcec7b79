#include "core/random.hpp"

#include <cstdint>

#include <gtest/gtest.h>

namespace centrist::core {
namespace {

// The published outputs of the reference implementation, Blackman & Vigna's
// xoshiro256starstar.c, started from the state {1, 2, 3, 4} (the vector the
// rand_xoshiro crate and other ports test against). The first two follow by
// hand: rotl(2 * 5, 7) * 9 = 1280 * 9 = 11520; after one step s[1] = 0.
TEST(Rng, Xoshiro256StarStarReferenceOutputs) {
  Rng rng(std::array<std::uint64_t, 4>{1, 2, 3, 4});
  const std::uint64_t expected[] = {11520ULL,
                                    0ULL,
                                    1509978240ULL,
                                    1215971899390074240ULL,
                                    1216172134540287360ULL,
                                    607988272756665600ULL,
                                    16172922978634559625ULL,
                                    8476171486693032832ULL,
                                    10595114339597558777ULL,
                                    2904607092377533576ULL};
  for (std::uint64_t e : expected) EXPECT_EQ(rng.next(), e);
}

// SplitMix64 (Vigna's splitmix64.c, Steele et al.'s SplittableRandom mixer)
// from the state 1234567: its commonly published first five outputs.
TEST(Rng, SplitMix64ReferenceOutputs) {
  std::uint64_t state = 1234567;
  const std::uint64_t expected[] = {6457827717110365317ULL, 3203168211198807973ULL, 9817491932198370423ULL,
                                    4593380528125082431ULL, 16408922859458223821ULL};
  for (std::uint64_t e : expected) EXPECT_EQ(splitmix64(state), e);
}

// Seeding is four SplitMix64 outputs from the seed, as the xoshiro authors
// recommend: the seeded generator equals the one started from those words.
TEST(Rng, SeedIsSplitMix64State) {
  std::uint64_t s = 1234567;
  std::array<std::uint64_t, 4> state{};
  for (auto& w : state) w = splitmix64(s);
  Rng seeded(std::uint64_t{1234567});
  Rng raw(state);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(seeded.next(), raw.next());
}

TEST(Rng, BelowAndUniformStayInRange) {
  Rng rng(std::uint64_t{7});
  for (int i = 0; i < 1000; ++i) {
    EXPECT_LT(rng.below(3), 3u);
    const double u = rng.uniform();
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}

}  // namespace
}  // namespace centrist::core
