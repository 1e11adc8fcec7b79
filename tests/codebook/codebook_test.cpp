#include "codebook/codebook.hpp"

#include <algorithm>
#include <fstream>

#include <gtest/gtest.h>

#include "codebook/cache_packed_descriptors.hpp"
#include "codebook/kmeans.hpp"
#include "codebook_test_data.hpp"
#include "core/dense_grid.hpp"
#include "core/model_file.hpp"
#include "core/random.hpp"
#include "support/test_support.hpp"

namespace centrist::codebook {
namespace {
namespace fs = std::filesystem;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

Codebook trained(CodebookKernel kernel, int k = 12, PatchParams pp = {}) {
  const PatchSet data = testdata::scene_patches(1500, 41, pp);
  KMeansParams p;
  p.k = k;
  p.kernel = kernel;
  p.seed = 3;
  Codebook cb = kmeans(data, p, pp).codebook;
  cb.set_dense_params(core::DenseParams{});
  return cb;
}

// ---- preprocessing -------------------------------------------------------

TEST(PatchPreprocessing, L1ScalesToIntegersWithHalvesRoundedUp) {
  std::uint16_t raw[kPatchDims] = {};
  raw[3] = 1;    // 128 * 1/256 = 0.5 -> 1
  raw[7] = 100;  // 50
  raw[9] = 155;  // 77.5 -> 78
  std::uint8_t b[kPatchDims];
  std::uint16_t v[kPatchDims];
  PatchParams pp;
  pp.normalization = PatchNormalization::l1;
  ASSERT_EQ(preprocess_patch(raw, -1.0f, pp, b, v), 3);
  EXPECT_EQ(b[0], 3);
  EXPECT_EQ(v[0], 1);
  EXPECT_EQ(b[1], 7);
  EXPECT_EQ(v[1], 50);
  EXPECT_EQ(b[2], 9);
  EXPECT_EQ(v[2], 78);
}

TEST(PatchPreprocessing, L1EqualsExactIntegerRounding) {
  core::Rng rng(99);
  std::uint8_t b[kPatchDims];
  std::uint16_t v[kPatchDims];
  for (int scale : {128, 100, 255, 4096}) {
    PatchParams pp;
    pp.normalization = PatchNormalization::l1;
    pp.scale = scale;
    for (int trial = 0; trial < 300; ++trial) {
      std::uint16_t raw[kPatchDims] = {};
      const int bins = 1 + static_cast<int>(rng.below(40));
      for (int t = 0; t < bins; ++t) raw[rng.below(kPatchDims)] += static_cast<std::uint16_t>(1 + rng.below(trial % 2 ? 60000 / bins : 30));
      std::uint64_t sum = 0;
      for (auto x : raw) sum += x;
      const int z = preprocess_patch(raw, -1.0f, pp, b, v);
      int t = 0;
      for (int d = 0; d < kPatchDims; ++d) {
        const std::uint64_t exact = (2ull * static_cast<std::uint64_t>(scale) * raw[d] + sum) / (2 * sum);
        if (exact == 0) continue;
        ASSERT_LT(t, z);
        EXPECT_EQ(b[t], d);
        EXPECT_EQ(v[t], exact) << "h " << raw[d] << " sum " << sum << " scale " << scale;
        ++t;
      }
      EXPECT_EQ(t, z);
    }
  }
}

TEST(PatchPreprocessing, SqrtAndNone) {
  std::uint16_t raw[kPatchDims] = {};
  raw[0] = 64;   // sqrt(1/4) * 128 = 64
  raw[1] = 192;  // sqrt(3/4) * 128 = 110.85 -> 111
  std::uint8_t b[kPatchDims];
  std::uint16_t v[kPatchDims];
  PatchParams pp;
  pp.normalization = PatchNormalization::sqrt;
  ASSERT_EQ(preprocess_patch(raw, -1.0f, pp, b, v), 2);
  EXPECT_EQ(v[0], 64);
  EXPECT_EQ(v[1], 111);
  pp.normalization = PatchNormalization::none;
  ASSERT_EQ(preprocess_patch(raw, -1.0f, pp, b, v), 2);
  EXPECT_EQ(v[0], 64);
  EXPECT_EQ(v[1], 192);
}

// The lookup table must give preprocess_patch's values exactly, for patches
// with the table's sum (looked up) and with other sums (computed).
TEST(PatchPreprocessing, ValueTableGivesTheComputedValues) {
  core::Rng rng(7);
  for (PatchNormalization norm : {PatchNormalization::none, PatchNormalization::l1, PatchNormalization::sqrt}) {
    for (int scale : {128, 37, 4096}) {
      PatchParams pp;
      pp.normalization = norm;
      pp.scale = scale;
      const PatchValueTable table(pp, 256);
      EXPECT_EQ(table.sum(), 256u);
      for (int trial = 0; trial < 400; ++trial) {
        std::uint16_t raw[kPatchDims] = {};
        // Half the patches sum to 256 (a 16x16 patch), the others to 196 or 100.
        const int total = trial % 2 ? 256 : (trial % 4 ? 196 : 100);
        for (int t = 0; t < total; ++t) ++raw[rng.below(trial % 3 ? 12 : kPatchDims)];
        std::uint8_t b1[kPatchDims], b2[kPatchDims];
        std::uint16_t v1[kPatchDims], v2[kPatchDims];
        const int z1 = preprocess_patch(raw, -1.0f, pp, b1, v1);
        const int z2 = preprocess_patch(raw, -1.0f, pp, b2, v2, table);
        ASSERT_EQ(z1, z2) << to_string(norm) << " scale " << scale << " trial " << trial;
        for (int t = 0; t < z1; ++t) {
          ASSERT_EQ(b1[t], b2[t]);
          ASSERT_EQ(v1[t], v2[t]) << to_string(norm) << " scale " << scale << " count " << raw[b1[t]];
        }
      }
    }
  }
}

TEST(PatchPreprocessing, LowVarianceAndEmptyPatchesAreLeftOut) {
  std::uint16_t raw[kPatchDims] = {};
  std::uint8_t b[kPatchDims];
  std::uint16_t v[kPatchDims];
  PatchParams pp;
  EXPECT_EQ(preprocess_patch(raw, 100.0f, pp, b, v), -1);  // all zero
  raw[5] = 256;
  EXPECT_EQ(preprocess_patch(raw, 4.99f, pp, b, v), -1);
  EXPECT_EQ(preprocess_patch(raw, 5.0f, pp, b, v), 1);
  EXPECT_EQ(preprocess_patch(raw, -1.0f, pp, b, v), 1);  // unknown variance: kept
  pp.min_variance = 0.0f;
  EXPECT_EQ(preprocess_patch(raw, 0.0f, pp, b, v), 1);
}

TEST(PatchPreprocessing, NamesRoundTrip) {
  for (auto n : {PatchNormalization::none, PatchNormalization::l1, PatchNormalization::sqrt})
    EXPECT_EQ(patch_normalization_from_string(to_string(n)), n);
  EXPECT_THROW(patch_normalization_from_string("l2"), std::invalid_argument);
  EXPECT_EQ(codebook_kernel_from_string("hik"), CodebookKernel::hik);
  EXPECT_THROW(codebook_kernel_from_string("chi2"), std::invalid_argument);
  PatchParams bad;
  bad.scale = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// ---- assignment ------------------------------------------------------------

class CodebookBothKernels : public ::testing::TestWithParam<CodebookKernel> {};

TEST_P(CodebookBothKernels, AssignsDescriptorsAndLeavesOutFlatPatches) {
  const Codebook cb = trained(GetParam());
  cv::Mat1b image = centrist::testing::synthetic_scene(2, 80, 96, 5);
  image(cv::Rect(0, 0, 40, 40)).setTo(128);  // flat corner: variance 0
  const core::DenseDescriptors d = core::dense_centrist(image);
  std::vector<int> words;
  cb.assign(d, words);
  ASSERT_EQ(words.size(), d.count());
  std::uint8_t b[kPatchDims];
  std::uint16_t v[kPatchDims];
  int left_out = 0;
  for (std::size_t i = 0; i < d.count(); ++i) {
    const int z = preprocess_patch(d.row(i), d.variances[i], cb.patch_params(), b, v);
    if (z < 0) {
      EXPECT_EQ(words[i], -1);
      ++left_out;
      continue;
    }
    EXPECT_EQ(words[i], cb.nearest(b, v, z));
    // The nearest codeword by the reported distances, first on ties.
    std::vector<double> dist(static_cast<std::size_t>(cb.size()));
    cb.distances(b, v, z, dist.data());
    int best = 0;
    for (int j = 1; j < cb.size(); ++j)
      if (dist[static_cast<std::size_t>(j)] < dist[static_cast<std::size_t>(best)]) best = j;
    EXPECT_EQ(words[i], best);
  }
  EXPECT_GT(left_out, 0);
  // Raw histograms with the same variances give the same words; without
  // variances nothing but empty rows is left out.
  std::vector<int> again;
  cb.assign_histograms(d.histograms.data(), d.count(), again, d.variances.data());
  EXPECT_EQ(again, words);
  cb.assign_histograms(d.histograms.data(), d.count(), again);
  for (int w : again) EXPECT_GE(w, 0);
  // From a packed set's sparse entries: the same words, image by image.
  PackedDescriptors set;
  set.append(core::dense_centrist(centrist::testing::synthetic_scene(1, 70, 90, 8)));
  set.append(d);
  cb.assign_packed(set, 1, again);
  EXPECT_EQ(again, words);
  std::vector<int> first;
  cb.assign(set.unpack(0), first);
  cb.assign_packed(set, 0, again);
  EXPECT_EQ(again, first);
  EXPECT_THROW(cb.assign_packed(set, 2, again), std::out_of_range);
}

// Euclidean assignment (groups of patches against the centres block by
// block) against the reported distances, first index on ties, for K = 1,
// K not a multiple of the blocks and K > 1000, with repeated centres (ties
// across blocks) and more patches than one group.
TEST(EuclideanAssign, NearestByDistancesFirstOnTiesForAnyK) {
  const PatchSet data = testdata::scene_patches(300, 47);
  std::uint16_t x[kPatchDims];
  for (int k : {1, 17, 200, 1003}) {
    core::Rng rng(static_cast<std::uint64_t>(k));
    std::vector<std::int32_t> q(static_cast<std::size_t>(k) * kPatchDims);
    for (int j = 0; j < k; ++j) {
      // Every third centre repeats an earlier one, often in another block.
      const auto to = q.begin() + static_cast<std::ptrdiff_t>(j) * kPatchDims;
      if (j % 3 == 2) {
        std::copy_n(q.begin() + static_cast<std::ptrdiff_t>(rng.below(static_cast<std::uint64_t>(j))) * kPatchDims,
                    kPatchDims, to);
      } else {
        data.dense_row(rng.below(data.size()), x);
        for (int d = 0; d < kPatchDims; ++d) to[d] = x[d] << 2;
      }
    }
    const Codebook cb = Codebook::euclidean(PatchParams{}, q, k, 2);
    std::vector<int> words;
    cb.assign(data, words);
    ASSERT_EQ(words.size(), data.size());
    std::vector<double> dist(static_cast<std::size_t>(k));
    int ties = 0;
    for (std::size_t i = 0; i < data.size(); ++i) {
      cb.distances(data.bins(i), data.values(i), data.nnz(i), dist.data());
      const auto best = std::min_element(dist.begin(), dist.end());
      EXPECT_EQ(words[i], best - dist.begin()) << "K " << k << " patch " << i;
      ties += std::count(dist.begin(), dist.end(), *best) > 1;
    }
    if (k >= 200) {
      EXPECT_GT(ties, 0) << "K " << k;  // the repeated centres do tie
    }
  }
}

TEST_P(CodebookBothKernels, EuclideanDistancesMatchExplicitCentres) {
  if (GetParam() != CodebookKernel::euclidean) GTEST_SKIP() << "HIK distances are checked in kmeans_test";
  const Codebook cb = trained(GetParam());
  const PatchSet data = testdata::scene_patches(200, 43);
  std::vector<double> dist(static_cast<std::size_t>(cb.size()));
  std::uint16_t x[kPatchDims];
  for (std::size_t i = 0; i < data.size(); ++i) {
    cb.distances(data.bins(i), data.values(i), data.nnz(i), dist.data());
    data.dense_row(i, x);
    for (int j = 0; j < cb.size(); ++j) {
      double d2 = 0;
      for (int d = 0; d < kPatchDims; ++d) {
        const double diff = x[d] - static_cast<double>(cb.centres()[static_cast<std::size_t>(j) * kPatchDims + static_cast<std::size_t>(d)]);
        d2 += diff * diff;
      }
      EXPECT_NEAR(dist[static_cast<std::size_t>(j)], d2, 1e-9 * d2 + 1e-9);
    }
  }
}

TEST_P(CodebookBothKernels, FlannAgreesWithExactOnMostPatches) {
  const Codebook cb = trained(GetParam(), 40);
  const PatchSet data = testdata::scene_patches(3000, 47);
  std::vector<int> exact, approx, approx2;
  cb.assign(data, exact);
  AssignOptions o;
  o.method = AssignMethod::flann;
  cb.assign(data, approx, o);
  cb.assign(data, approx2, o);
  EXPECT_EQ(approx, approx2);  // reproducible
  std::size_t same = 0;
  for (std::size_t i = 0; i < exact.size(); ++i) same += exact[i] == approx[i];
  EXPECT_GT(static_cast<double>(same) / static_cast<double>(exact.size()), 0.8);
  // With every codeword a candidate the result is exact.
  o.candidates = cb.size();
  cb.assign(data, approx, o);
  EXPECT_EQ(approx, exact);
}

// ---- files -----------------------------------------------------------------

TEST_P(CodebookBothKernels, SaveLoadSaveGivesIdenticalBytesAndAssignments) {
  centrist::testing::ScratchDir dir("codebook-roundtrip");
  const Codebook cb = trained(GetParam(), 10);
  const PatchSet data = testdata::scene_patches(500, 53);
  std::vector<int> before, after;
  cb.assign(data, before);
  for (auto format : {core::ArchiveFormat::binary, core::ArchiveFormat::text, core::ArchiveFormat::xml}) {
    const fs::path a = dir / ("a-" + core::to_string(format)), b = dir / ("b-" + core::to_string(format));
    cb.save(a, format);
    const Codebook back = Codebook::load(a);
    back.save(b, format);
    EXPECT_EQ(read_bytes(a), read_bytes(b)) << core::to_string(format);
    EXPECT_EQ(back.size(), cb.size());
    EXPECT_EQ(back.kernel(), cb.kernel());
    EXPECT_EQ(back.patch_params(), cb.patch_params());
    EXPECT_EQ(back.dense_params(), cb.dense_params());
    EXPECT_EQ(back.training_info(), cb.training_info());
    back.assign(data, after);
    EXPECT_EQ(after, before);
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, CodebookBothKernels, ::testing::Values(CodebookKernel::euclidean, CodebookKernel::hik),
                         [](const auto& info) { return to_string(info.param); });

TEST(CodebookFile, TruncatedOrCorruptedFilesGiveClearErrors) {
  centrist::testing::ScratchDir dir("codebook-corrupt");
  const fs::path good = dir / "good.cnt";
  trained(CodebookKernel::hik, 8).save(good);
  const std::string bytes = read_bytes(good);

  const fs::path cut = dir / "cut.cnt";
  write_bytes(cut, bytes.substr(0, bytes.size() / 2));
  try {
    (void)Codebook::load(cut);
    FAIL() << "truncated file loaded";
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.cnt"), std::string::npos) << e.what();
  }

  std::string flipped = bytes;
  flipped[flipped.size() - 10] ^= 0x20;
  const fs::path bad = dir / "flipped.cnt";
  write_bytes(bad, flipped);
  EXPECT_THROW((void)Codebook::load(bad), ModelFileError);

  const fs::path other = dir / "other.cnt";
  core::save_object(other, "pact", std::string("not a codebook"));
  try {
    (void)Codebook::load(other);
    FAIL() << "a file of another kind loaded";
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("other.cnt"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)Codebook::load(dir / "missing.cnt"), ModelFileError);
}

TEST(CodebookFile, EmptyCodebookCannotBeSavedOrUsed) {
  centrist::testing::ScratchDir dir("codebook-empty");
  const Codebook empty;
  EXPECT_TRUE(empty.empty());
  EXPECT_THROW(empty.save(dir / "x.cnt"), std::logic_error);
  std::vector<int> words;
  EXPECT_THROW(empty.assign(PatchSet{}, words), std::logic_error);
}

TEST(CodebookFactories, RejectBadInput) {
  EXPECT_THROW(Codebook::euclidean(PatchParams{}, std::vector<std::int32_t>(10), 1, 4), std::invalid_argument);
  EXPECT_THROW(Codebook::euclidean(PatchParams{}, std::vector<std::int32_t>(256), 1, 17), std::invalid_argument);
  const PatchSet data = testdata::scene_patches(10, 3);
  EXPECT_THROW(Codebook::hik(PatchParams{}, data, std::vector<int>(data.size(), 0), 2), std::invalid_argument);  // empty cluster
  EXPECT_THROW(Codebook::hik(PatchParams{}, data, std::vector<int>(data.size(), 5), 2), std::invalid_argument);
}

}  // namespace
}  // namespace centrist::codebook
