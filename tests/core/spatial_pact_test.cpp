#include "core/spatial_pact.hpp"

#include <atomic>
#include <cstring>
#include <numeric>
#include <utility>

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include "core/centrist.hpp"
#include "core/image.hpp"
#include "core/random.hpp"
#include "core/spatial_pyramid.hpp"
#include "support/test_support.hpp"

namespace centrist::core {
namespace {
namespace fs = std::filesystem;

std::vector<cv::Mat1b> synthetic_images(int n, int rows, int cols, std::uint64_t seed) {
  std::vector<cv::Mat1b> images;
  for (int i = 0; i < n; ++i) images.push_back(testing::synthetic_scene(i, rows, cols, derive_seed(seed, i)));
  return images;
}

// Training images for most tests: 5 kinds x 4, enough blocks for 40 directions.
const std::vector<cv::Mat1b>& training_images() {
  static const std::vector<cv::Mat1b> images = synthetic_images(20, 120, 136, 17);
  return images;
}

bool same_bits(const RowMatrixF& a, const RowMatrixF& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(float) * static_cast<std::size_t>(a.size())) == 0;
}

TEST(PactParams, DefaultsAndValidation) {
  const PactParams p;
  EXPECT_EQ(p.levels, 2);
  EXPECT_EQ(p.components, 40);
  EXPECT_FALSE(p.sobel);
  EXPECT_TRUE(p.block_stats);
  EXPECT_EQ(p.pca_images_per_class, 100);
  EXPECT_NO_THROW(p.validate());
  auto bad = [](auto change) {
    PactParams q;
    change(q);
    return q;
  };
  EXPECT_THROW(bad([](PactParams& q) { q.levels = -1; }).validate(), std::invalid_argument);
  EXPECT_THROW(bad([](PactParams& q) { q.levels = 7; }).validate(), std::invalid_argument);
  EXPECT_THROW(bad([](PactParams& q) { q.components = 0; }).validate(), std::invalid_argument);
  EXPECT_THROW(bad([](PactParams& q) { q.components = 254; }).validate(), std::invalid_argument);
  EXPECT_THROW(bad([](PactParams& q) { q.pca_images_per_class = 0; }).validate(), std::invalid_argument);
}

TEST(SpatialPact, FeatureLengths) {
  PactParams p;
  EXPECT_EQ(SpatialPact::dimension_for(p), 1302);  // (40 + 2) x 31, paper IV-A
  p.block_stats = false;
  EXPECT_EQ(SpatialPact::dimension_for(p), 1240);  // 40 x 31 (1-NN)
  p.block_stats = true;
  p.sobel = true;
  EXPECT_EQ(SpatialPact::dimension_for(p), 2604);
  p.sobel = false;
  const int blocks[] = {1, 6, 31, 144};
  for (int levels = 0; levels <= 3; ++levels) {
    p.levels = levels;
    EXPECT_EQ(SpatialPact::dimension_for(p), 42 * blocks[levels]) << levels;
  }
}

TEST(SpatialPact, TrainedEncodersDescribeWithTheirLength) {
  for (int levels = 0; levels <= 3; ++levels) {
    for (const bool sobel : {false, true}) {
      if (sobel && levels != 1) continue;  // one Sobel case keeps the suite fast
      PactParams p;
      p.levels = levels;
      p.sobel = sobel;
      p.components = 12;
      const SpatialPact pact = SpatialPact::train(training_images(), p);
      ASSERT_TRUE(pact.trained());
      EXPECT_EQ(pact.block_count(), pyramid_block_count(levels));
      EXPECT_EQ(pact.dimension(), (sobel ? 2 : 1) * pyramid_block_count(levels) * 14);
      const std::vector<float> f = pact.describe(training_images()[3]);
      EXPECT_EQ(f.size(), static_cast<std::size_t>(pact.dimension()));
      for (float v : f) ASSERT_TRUE(std::isfinite(v));
      EXPECT_EQ(pact.sobel_basis().empty(), !sobel);
    }
  }
}

TEST(SpatialPact, FeaturesAreProjectedNormalisedBlocksThenBlockStatistics) {
  PactParams p;
  p.sobel = true;
  const SpatialPact pact = SpatialPact::train(training_images(), p);
  const cv::Mat1b image = testing::synthetic_scene(2, 130, 150, 99);
  const std::vector<float> f = pact.describe(image);
  const int c = p.components;
  const int per_block = c + 2;
  const std::size_t half = 31u * per_block;
  std::vector<float> coords(static_cast<std::size_t>(c));
  for (int channel = 0; channel < 2; ++channel) {
    const PactBlocks blocks = pact_blocks(channel == 0 ? image : sobel_magnitude(image), p.levels);
    const PcaBasis& basis = channel == 0 ? pact.basis() : pact.sobel_basis();
    for (int b = 0; b < blocks.count; ++b) {
      const float* got = f.data() + channel * half + static_cast<std::size_t>(b) * per_block;
      basis.project(blocks.row(b), coords.data());
      for (int k = 0; k < c; ++k) EXPECT_NEAR(got[k], coords[static_cast<std::size_t>(k)], 1e-5f) << channel << "/" << b;
      EXPECT_EQ(got[c], blocks.mean[static_cast<std::size_t>(b)]);
      EXPECT_EQ(got[c + 1], blocks.stddev[static_cast<std::size_t>(b)]);
      // |coordinates| <= 1: a unit vector projected on orthonormal rows.
      double sq = 0;
      for (int k = 0; k < c; ++k) sq += static_cast<double>(got[k]) * got[k];
      EXPECT_LE(sq, 1.0 + 1e-5);
    }
  }
  // Without block stats: the same coordinates, packed.
  PactParams q = p;
  q.block_stats = false;
  const SpatialPact nn = SpatialPact::train(training_images(), q);
  const std::vector<float> g = nn.describe(image);
  ASSERT_EQ(g.size(), 2u * 31u * c);
  for (int b = 0; b < 62; ++b)
    for (int k = 0; k < c; ++k)
      EXPECT_EQ(g[static_cast<std::size_t>(b) * c + k], f[static_cast<std::size_t>(b) * per_block + k]);
}

TEST(SpatialPact, TrainedBasisIsOrthonormalAndZeroMean) {
  const SpatialPact pact = SpatialPact::train(training_images(), PactParams{});
  const Eigen::MatrixXd b = pact.basis().basis().cast<double>();
  ASSERT_EQ(b.rows(), 40);
  ASSERT_EQ(b.cols(), kPactBins);
  EXPECT_LT((b * b.transpose() - Eigen::MatrixXd::Identity(40, 40)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(b.rowwise().sum().cwiseAbs().maxCoeff(), 1e-5);
  // A basis vector, described as a block, has coordinate 1 on itself only.
  std::vector<float> coords(40);
  pact.basis().project(pact.basis().basis().row(7).data(), coords.data());
  for (int k = 0; k < 40; ++k) EXPECT_NEAR(coords[static_cast<std::size_t>(k)], k == 7 ? 1.0f : 0.0f, 1e-5f);
  // The eigenvalues are the energies of the training blocks along each vector.
  double energy = 0;
  for (const cv::Mat1b& image : training_images()) {
    const PactBlocks blocks = pact_blocks(image, 2);
    for (int k = 0; k < blocks.count; ++k) {
      pact.basis().project(blocks.row(k), coords.data());
      energy += static_cast<double>(coords[0]) * coords[0];
    }
  }
  EXPECT_NEAR(energy, pact.basis().eigenvalues()(0), 1e-4 * energy);
  EXPECT_NEAR(pact.basis().total_energy(), 20.0 * 31.0, 1e-6);  // unit-norm blocks (none flat here)
}

TEST(SpatialPact, SaveLoadRoundTripIsByteAndBitIdentical) {
  testing::ScratchDir dir("spatial-pact");
  PactParams p;
  p.sobel = true;
  p.components = 30;
  const SpatialPact pact = SpatialPact::train(training_images(), p);
  const std::vector<cv::Mat1b> images = synthetic_images(6, 110, 125, 3);
  const RowMatrixF before = pact.describe_all(images);
  for (ArchiveFormat f : {ArchiveFormat::binary, ArchiveFormat::text, ArchiveFormat::xml}) {
    const fs::path file = dir / ("pact-" + to_string(f));
    pact.save(file, f);
    EXPECT_EQ(read_model_header(file).kind, "pact");
    const SpatialPact back = SpatialPact::load(file);
    EXPECT_EQ(back.params(), p);
    EXPECT_TRUE(same_bits(back.describe_all(images), before)) << to_string(f);
    const fs::path again = dir / ("again-" + to_string(f));
    back.save(again, f);
    EXPECT_EQ(read_whole_file(again), read_whole_file(file)) << to_string(f);
  }
  EXPECT_THROW(load_object<SpatialPact>(dir / "pact-binary", "codebook"), ModelFileError);
  EXPECT_THROW(SpatialPact::load(dir / "missing"), ModelFileError);
}

// Blocks computed once (as an experiment caches them over splits) give the
// same basis and the same features as training and describing from pixels.
TEST(SpatialPact, PrecomputedBlocksGiveTheSameBasisAndFeatures) {
  const std::vector<cv::Mat1b> images = synthetic_images(5, 110, 125, 4);
  for (const auto& [sobel, levels] : {std::pair{true, 2}, std::pair{false, 0}}) {
    {
      PactParams p;
      p.sobel = sobel;
      p.levels = levels;
      std::vector<PactImageBlocks> blocks;
      for (const cv::Mat1b& image : training_images()) blocks.push_back(pact_image_blocks(image, levels, sobel));
      std::vector<const PactImageBlocks*> pointers;
      for (const auto& b : blocks) pointers.push_back(&b);
      const SpatialPact from_pixels = SpatialPact::train(training_images(), p);
      const SpatialPact from_blocks = SpatialPact::train_from_blocks(pointers, p);
      EXPECT_EQ(serialize_to_string(from_blocks), serialize_to_string(from_pixels)) << "sobel " << sobel << " L " << levels;
      std::vector<PactImageBlocks> test_blocks;
      for (const cv::Mat1b& image : images) test_blocks.push_back(pact_image_blocks(image, levels, sobel));
      std::vector<const PactImageBlocks*> test_pointers;
      for (const auto& b : test_blocks) test_pointers.push_back(&b);
      EXPECT_EQ(from_pixels.describe_all_blocks(test_pointers), from_pixels.describe_all(images));
    }
  }
  // Blocks of another depth, or without the Sobel channel the encoder needs.
  PactParams with_sobel;
  with_sobel.sobel = true;
  const SpatialPact pact = SpatialPact::train(training_images(), with_sobel);
  const PactImageBlocks plain = pact_image_blocks(images[0], 2, false);
  const PactImageBlocks shallow = pact_image_blocks(images[0], 1, true);
  std::vector<float> out(static_cast<std::size_t>(pact.dimension()));
  EXPECT_THROW(pact.describe(plain, out.data()), std::invalid_argument);
  EXPECT_THROW(pact.describe(shallow, out.data()), std::invalid_argument);
  EXPECT_THROW(SpatialPact::train_from_blocks({&plain}, with_sobel), std::invalid_argument);
  EXPECT_THROW(SpatialPact::train_from_blocks({}, with_sobel), std::invalid_argument);
}

TEST(SpatialPact, UntrainedEncoderCannotBeSavedOrUsed) {
  testing::ScratchDir dir("spatial-pact-untrained");
  const SpatialPact empty;
  EXPECT_FALSE(empty.trained());
  EXPECT_THROW(empty.save(dir / "x"), std::invalid_argument);
  EXPECT_THROW(save_object(dir / "y", kPactKind, empty), std::invalid_argument);
  EXPECT_THROW(empty.describe(training_images()[0]), std::invalid_argument);
  EXPECT_THROW(empty.describe_all(training_images()), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "x"));
}

TEST(SpatialPact, LoadRejectsAnInconsistentFile) {
  testing::ScratchDir dir("spatial-pact-inconsistent");
  PactParams p;
  p.components = 10;
  const SpatialPact pact = SpatialPact::train(training_images(), p);
  // Re-pack the payload with the components field changed: a valid
  // container whose basis no longer fits its params.
  std::string xml = serialize_to_string(pact, ArchiveFormat::xml);
  const std::string from = "<components>10</components>";
  const auto at = xml.find(from);
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, from.size(), "<components>11</components>");
  write_model_file(dir / "bad", pack_model_file(kPactKind, ArchiveFormat::xml, xml));
  try {
    SpatialPact::load(dir / "bad");
    FAIL() << "inconsistent file accepted";
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("basis"), std::string::npos) << e.what();
  }
}

TEST(SpatialPact, SameResultsWithOneAndTwoThreads) {
  PactParams p;
  p.sobel = true;
  const std::vector<cv::Mat1b> images = synthetic_images(27, 100, 118, 5);  // 4 leaves of 8, uneven
  SpatialPact one, two;
  RowMatrixF f1, f2;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = SpatialPact::train(images, p);
    f1 = one.describe_all(images);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = SpatialPact::train(images, p);
    f2 = two.describe_all(images);
  }
  EXPECT_TRUE(same_bits(one.basis().basis(), two.basis().basis()));
  EXPECT_TRUE(same_bits(one.sobel_basis().basis(), two.sobel_basis().basis()));
  EXPECT_EQ(one.basis().eigenvalues(), two.basis().eigenvalues());
  EXPECT_TRUE(same_bits(f1, f2));
  // describe_all row i == describe(image i).
  for (std::size_t i = 0; i < images.size(); i += 7) {
    const std::vector<float> f = one.describe(images[i]);
    EXPECT_EQ(std::memcmp(f.data(), f1.row(static_cast<Eigen::Index>(i)).data(), f.size() * sizeof(float)), 0) << i;
  }
}

TEST(SpatialPact, BadInputsNameTheImage) {
  std::vector<cv::Mat1b> images = training_images();
  images.push_back(cv::Mat1b(15, 200, static_cast<unsigned char>(0)));  // too short for L = 2
  try {
    SpatialPact::train(images, PactParams{});
    FAIL() << "tiny image accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("image 20"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SpatialPact::train({}, PactParams{}), std::invalid_argument);
  const SpatialPact pact = SpatialPact::train(training_images(), PactParams{});
  EXPECT_THROW(pact.describe(cv::Mat1b()), std::invalid_argument);
  EXPECT_THROW(pact.describe(cv::Mat1b(40, 15, static_cast<unsigned char>(0))), std::invalid_argument);
  images.back() = cv::Mat1b();
  try {
    pact.describe_all(images);
    FAIL() << "empty image accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("image 20"), std::string::npos) << e.what();
  }
}

class CancelAfter : public Progress {
 public:
  explicit CancelAfter(int n) : left_(n) {}
  void begin(std::string_view, std::size_t) override {}
  void advance(std::size_t) override {
    if (--left_ < 0) throw Cancelled();
  }
  void end(std::string_view) override {}
  void note(std::string_view) override {}

 private:
  std::atomic<int> left_;
};

TEST(SpatialPact, CancellationPropagates) {
  CancelAfter cancel(3);
  EXPECT_THROW(SpatialPact::train(training_images(), PactParams{}, cancel), Cancelled);
  const SpatialPact pact = SpatialPact::train(training_images(), PactParams{});
  CancelAfter cancel2(3);
  EXPECT_THROW(pact.describe_all(training_images(), cancel2), Cancelled);
}

TEST(SpatialPact, PcaTrainingIndicesTakeTheFirstOfEachClass) {
  Dataset data;
  data.class_names = {"a", "b", "c"};
  for (int label = 0; label < 3; ++label)
    for (int i = 0; i < 4; ++i) data.images.push_back({fs::path("x"), label});
  // indices: a 0..3, b 4..7, c 8..11
  EXPECT_EQ(pca_training_indices(data, {11, 1, 2, 3, 5, 9, 10, 8}, 2),
            (std::vector<std::size_t>{1, 2, 5, 8, 9}));
  std::vector<std::size_t> all(12);
  std::iota(all.begin(), all.end(), 0);
  EXPECT_EQ(pca_training_indices(data, all, 1), (std::vector<std::size_t>{0, 4, 8}));
  EXPECT_EQ(pca_training_indices(data, all, 100), all);
  EXPECT_THROW(pca_training_indices(data, {12}, 1), std::invalid_argument);
  EXPECT_THROW(pca_training_indices(data, all, 0), std::invalid_argument);
}

TEST(SpatialPact, RealSceneImages) {
  CENTRIST_REQUIRE_SCENE15(root);
  const Dataset data = scan_dataset(root);
  std::vector<std::size_t> all(data.images.size());
  std::iota(all.begin(), all.end(), 0);
  const std::vector<std::size_t> picked = pca_training_indices(data, all, 3);
  ASSERT_EQ(picked.size(), 45u);
  std::vector<cv::Mat1b> images;
  for (std::size_t i : picked) images.push_back(load_gray(data.images[i].path));
  const SpatialPact pact = SpatialPact::train(images, PactParams{});
  // CENTRIST blocks live near a low-dimensional subspace (paper III-D):
  // 40 of 253 directions hold most of their energy.
  EXPECT_GT(pact.basis().eigenvalues().sum() / pact.basis().total_energy(), 0.5);
  const RowMatrixF f = pact.describe_all(images);
  EXPECT_EQ(f.cols(), 1302);
  EXPECT_TRUE(f.allFinite());
}

}  // namespace
}  // namespace centrist::core
