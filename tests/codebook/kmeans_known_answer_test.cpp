// k-means on a literal data set small enough to follow by hand, under HIK
// and under the Euclidean distance from the same seeds: the two spaces
// disagree on one point, which tells them apart.
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "codebook/kmeans.hpp"

namespace centrist::codebook {
namespace {

// Four patches: bin 0 holds 1, 4, 6, 12; bin 1 holds 1 in each (a constant
// that cancels in every distance). Seeds: patches 0 and 1.
PatchSet four_patches() {
  PatchSet s;
  for (std::uint16_t v : {1, 4, 6, 12}) {
    const std::uint8_t bins[2] = {0, 1};
    const std::uint16_t values[2] = {v, 1};
    s.push_back(bins, values, 2);
  }
  return s;
}

// HIK, by hand. The squared feature-space distance of two points is
// k(x,x) + k(y,y) - 2 k(x,y) = sum |x_d - y_d|, so from the seeds 1 and 4:
// 6 -> 4 (2 against 5), 12 -> 4 (8 against 11): clusters {1}, {4, 6, 12}.
// The centre of B = {4, 6, 12} is implicit; d(x, B) = k(x,x) -
// (2/3) sum_B min(x, b) + (1/9) sum_{B x B} min(b, b') with the last sum
// 4+4+4 + 4+6+6 + 4+6+12 = 50 (bin 1 cancels: 1 - 2 + 1):
//   x = 4: 4 - (2/3) 12 + 50/9 = 1.56, against d(4, {1}) = 3  -> stays in B
//   x = 6: 6 - (2/3) 16 + 50/9 = 0.89 -> B;  x = 12: 12 - (2/3) 22 + 50/9 = 2.89 -> B
// so nothing moves. J = (1/N)(sum k(x,x) - sum_j b_j / n_j) over bin 0
// (bin 1 adds 4 to both terms) = (23 - 1/1 - 50/3) / 4 = 4/3.
TEST(KMeansKnownAnswer, HikKeepsTheMiddlePointWithTheFarCluster) {
  KMeansParams p;
  p.k = 2;
  p.kernel = CodebookKernel::hik;
  const KMeansResult r = kmeans(four_patches(), p, PatchParams{}, no_progress(), {0, 1});
  EXPECT_EQ(r.labels, (std::vector<int>{0, 1, 1, 1}));
  EXPECT_NEAR(r.objective(), 4.0 / 3.0, 1e-9);
  EXPECT_TRUE(r.converged);
}

// Euclidean, by hand, from the same seeds: first {1}, {4, 6, 12} as above
// (squared distances 9 against 0, 25 against 4, 121 against 64); the mean of
// B is 22/3 = 7.33, so 4 moves to A (9 against 11.1); then A = {1, 4} (mean
// 2.5) and B = {6, 12} (mean 9): 6 stays in B (9 against 12.25). J =
// ((1.5^2 + 1.5^2) + (3^2 + 3^2)) / 4 = 22.5 / 4 = 5.625.
TEST(KMeansKnownAnswer, EuclideanMovesTheMiddlePoint) {
  KMeansParams p;
  p.k = 2;
  p.kernel = CodebookKernel::euclidean;
  const KMeansResult r = kmeans(four_patches(), p, PatchParams{}, no_progress(), {0, 1});
  EXPECT_EQ(r.labels, (std::vector<int>{0, 0, 1, 1}));
  EXPECT_NEAR(r.objective(), 5.625, 1e-9);
}

}  // namespace
}  // namespace centrist::codebook
