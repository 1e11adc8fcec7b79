// Bag-of-words encoding speed on 15-scene (project issue 4), side by side in
// one run on the same images and the same K = 200 codebook:
//
//  1. the whole pipeline per image (JPEG decode, dense CENTRIST, exact
//     nearest-codeword assignment, level-2 pyramid): ours against a
//     straightforward pipeline (cv::imdecode, the naive per-patch CENTRIST
//     loop, brute-force assignment as one Eigen GEMM ||x||^2 - 2 x.c + ||c||^2,
//     core::PyramidIndex per patch), on 1 and 2 threads;
//  2. assignment + histogram on the same descriptors: ours (assignment and
//     pyramid) against OpenCV's cv::BOWImgDescriptorExtractor with a
//     cv::BFMatcher (NORM_L2, the same centres, a plain bag without pyramid;
//     it gets the patches already preprocessed as float rows);
//  3. the experiment's fast path: re-encoding a whole PackedDescriptors set
//     (descriptors in memory) on 2 threads, with the share of the pyramid;
//  4. a codeword map of a 256 x 256 image on one core, against the per-pixel
//     brute force (codeword_map_naive).
//
//   bench_encode_compare [--images N] [--reps R] [--json FILE]
//
// N images (default 450: 30 per class, round-robin over the classes) are
// read into memory first, so file I/O is not measured. Times are the fastest
// of R repetitions (default 3) of each stage, ours and the peer alternately.
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#ifdef CENTRIST_HAVE_FEATURES2D
#include <opencv2/features2d.hpp>
#endif

#include "codebook/bow_encoder.hpp"
#include "codebook/cache_packed_descriptors.hpp"
#include "codebook/codeword_map.hpp"
#include "codebook/train_codebook.hpp"
#include "core/dense_grid.hpp"
#include "core/image.hpp"
#include "core/spatial_pyramid.hpp"
#include "benchmarks/tools/comparison.hpp"

namespace {

using namespace centrist;
using bench::ComparisonRow;
using bench::min_seconds;
using RowMatrixXf = codebook::RowMatrixXf;

struct Image {
  std::filesystem::path path;
  std::vector<unsigned char> bytes;
};

// Preprocessed patches as dense float rows (the codebook's preprocessing),
// with the index of each kept patch.
struct FloatPatches {
  RowMatrixXf rows;
  std::vector<int> kept;  // kept[r] = patch index
};

FloatPatches float_patches(const core::DenseDescriptors& d, const codebook::PatchParams& params) {
  FloatPatches f;
  f.rows.setZero(static_cast<Eigen::Index>(d.count()), codebook::kPatchDims);
  std::uint8_t b[codebook::kPatchDims];
  std::uint16_t v[codebook::kPatchDims];
  Eigen::Index r = 0;
  for (std::size_t i = 0; i < d.count(); ++i) {
    const int z = codebook::preprocess_patch(d.row(i), d.variances[i], params, b, v);
    if (z < 0) continue;
    for (int t = 0; t < z; ++t) f.rows(r, b[t]) = v[t];
    f.kept.push_back(static_cast<int>(i));
    ++r;
  }
  f.rows.conservativeResize(r, codebook::kPatchDims);
  return f;
}

// The straightforward pipeline: imdecode, naive CENTRIST, GEMM brute force,
// PyramidIndex per patch, per-level normalisation.
class StraightforwardEncoder {
 public:
  StraightforwardEncoder(const codebook::Codebook& cb, const codebook::BowParams& params)
      : params_(params), patch_(cb.patch_params()), k_(cb.size()) {
    centres_ = Eigen::Map<const RowMatrixXf>(cb.centres().data(), k_, codebook::kPatchDims);
    norms_ = centres_.rowwise().squaredNorm().transpose();
  }
  std::vector<float> encode(const std::vector<unsigned char>& bytes, std::vector<int>* words_out = nullptr) const {
    const cv::Mat1b gray = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
    const core::DenseDescriptors d = core::dense_centrist_naive(gray);
    const FloatPatches f = float_patches(d, patch_);
    const RowMatrixXf dots = f.rows * centres_.transpose();
    std::vector<int> words(d.count(), -1);
    for (Eigen::Index r = 0; r < dots.rows(); ++r) {
      Eigen::Index best = 0;
      (norms_ - 2.0f * dots.row(r)).minCoeff(&best);
      words[static_cast<std::size_t>(f.kept[static_cast<std::size_t>(r)])] = static_cast<int>(best);
    }
    const core::PyramidIndex index(params_.levels, d.image_width, d.image_height);
    std::vector<float> v(codebook::bow_dimension(k_, params_.levels), 0.0f);
    std::vector<int> blocks;
    for (std::size_t i = 0; i < d.count(); ++i) {
      if (words[i] < 0) continue;
      blocks.clear();
      index.append_blocks_containing(d.centres[i], blocks);
      for (const int b : blocks) v[static_cast<std::size_t>(b) * static_cast<std::size_t>(k_) + static_cast<std::size_t>(words[i])] += 1.0f;
    }
    codebook::normalize_pyramid(v.data(), k_, params_);
    if (words_out) *words_out = std::move(words);
    return v;
  }

 private:
  codebook::BowParams params_;
  codebook::PatchParams patch_;
  int k_;
  RowMatrixXf centres_;
  Eigen::RowVectorXf norms_;
};

double per_image(double seconds, std::size_t n) { return seconds / static_cast<double>(n); }

}  // namespace

int main(int argc, char** argv) {
  bench::ComparisonArgs args;
  try {
    args = bench::parse_comparison_args(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  std::size_t n_images = 450;
  int reps = 3;
  for (std::size_t i = 0; i + 1 < args.rest.size(); i += 2) {
    if (args.rest[i] == "--images") n_images = std::strtoul(args.rest[i + 1].c_str(), nullptr, 10);
    if (args.rest[i] == "--reps") reps = std::max(1, std::atoi(args.rest[i + 1].c_str()));
  }
  const auto root = bench::scene15_dir();
  if (!root) {
    std::printf("15-scene not found (set CENTRIST_SCENE15): nothing measured\n");
    if (args.json) bench::write_json(*args.json, {});
    return 0;
  }
  std::vector<Image> images;
  for (const auto& f : bench::scene15_sample(*root, n_images)) images.push_back({f, bench::read_bytes(f)});
  const std::size_t n = images.size();

  // A K = 200 Euclidean codebook (the paper's) trained on 100 of the images.
  codebook::CodebookTrainingParams tp;
  tp.kmeans.k = 200;
  tp.kmeans.max_iterations = 15;
  tp.kmeans.seed = 4;
  std::vector<std::filesystem::path> train;
  for (std::size_t i = 0; i < std::min<std::size_t>(100, n); ++i) train.push_back(images[i].path);
  const codebook::Codebook cb = codebook::train_codebook(train, tp).codebook;
  const codebook::BowParams params;
  const codebook::BowEncoder ours(cb, params);
  const StraightforwardEncoder straight(cb, params);
  std::printf("# BoW encoding: %zu 15-scene images, K = %d (%s, %s patches), level-%d pyramid (%zu dims)\n\n", n,
              cb.size(), codebook::to_string(cb.kernel()).c_str(),
              codebook::to_string(cb.patch_params().normalization).c_str(), params.levels, ours.dimension());

  tbb::task_arena one(1), two(2);
  std::vector<ComparisonRow> rows;

  // 1. Whole pipeline, one thread then two.
  std::vector<std::vector<float>> out_ours(n), out_straight(n);
  std::vector<std::vector<int>> words_straight(n);
  auto run_ours = [&](std::size_t i) {
    std::vector<int> words;
    out_ours[i].resize(ours.dimension());
    ours.encode(core::dense_centrist(core::decode_gray(images[i].bytes, images[i].path)), out_ours[i].data(), words);
  };
  auto run_straight = [&](std::size_t i) { out_straight[i] = straight.encode(images[i].bytes, &words_straight[i]); };
  double ours1 = 1e300, straight1 = 1e300, ours2 = 1e300, straight2 = 1e300;
  for (int r = 0; r < reps; ++r) {
    ours1 = std::min(ours1, min_seconds([&] { one.execute([&] { for (std::size_t i = 0; i < n; ++i) run_ours(i); }); }, 1));
    straight1 = std::min(straight1, min_seconds([&] { one.execute([&] { for (std::size_t i = 0; i < n; ++i) run_straight(i); }); }, 1));
    ours2 = std::min(ours2, min_seconds([&] { two.execute([&] { tbb::parallel_for(std::size_t{0}, n, run_ours); }); }, 1));
    straight2 = std::min(straight2, min_seconds([&] { two.execute([&] { tbb::parallel_for(std::size_t{0}, n, run_straight); }); }, 1));
  }
  // Agreement of the two pipelines' codewords (float GEMM vs exact integers).
  std::size_t same = 0, total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<int> w;
    cb.assign(core::dense_centrist(core::decode_gray(images[i].bytes, images[i].path)), w);
    for (std::size_t p = 0; p < w.size(); ++p) {
      total += 1;
      same += w[p] == words_straight[i][p] ? 1 : 0;
    }
  }
  rows.push_back({"encode image (decode+CENTRIST+assign+pyramid), 1 thread", per_image(ours1, n),
                  "straightforward (imdecode, naive CENTRIST, GEMM brute force, PyramidIndex)", per_image(straight1, n)});
  rows.push_back({"encode image, 2 threads", per_image(ours2, n), "straightforward, 2 threads", per_image(straight2, n)});

  // 2. Assignment + histogram on the same descriptors.
  std::vector<core::DenseDescriptors> descriptors(n);
  std::vector<FloatPatches> floats(n);
  for (std::size_t i = 0; i < n; ++i) {
    descriptors[i] = core::dense_centrist(core::decode_gray(images[i].bytes, images[i].path));
    floats[i] = float_patches(descriptors[i], cb.patch_params());
  }
  auto run_assign = [&](std::size_t i) {
    std::vector<int> words;
    ours.encode(descriptors[i], out_ours[i].data(), words);
  };
  double assign1 = 1e300, assign2 = 1e300;
#ifdef CENTRIST_HAVE_FEATURES2D
  const cv::Mat vocabulary(cb.size(), codebook::kPatchDims, CV_32F, const_cast<float*>(cb.centres().data()));
  std::vector<cv::Mat> bow_out(n);
  auto run_bow = [&](std::size_t i) {
    cv::BOWImgDescriptorExtractor bow(cv::BFMatcher::create(cv::NORM_L2));
    bow.setVocabulary(vocabulary);
    if (floats[i].rows.rows() == 0) return;  // every patch uniform: OpenCV refuses empty input
    const cv::Mat desc(static_cast<int>(floats[i].rows.rows()), codebook::kPatchDims, CV_32F, floats[i].rows.data());
    bow.compute(desc, bow_out[i]);
  };
  double bow1 = 1e300, bow2 = 1e300;
#endif
  for (int r = 0; r < reps; ++r) {
    assign1 = std::min(assign1, min_seconds([&] { one.execute([&] { for (std::size_t i = 0; i < n; ++i) run_assign(i); }); }, 1));
    assign2 = std::min(assign2, min_seconds([&] { two.execute([&] { tbb::parallel_for(std::size_t{0}, n, run_assign); }); }, 1));
#ifdef CENTRIST_HAVE_FEATURES2D
    bow1 = std::min(bow1, min_seconds([&] { one.execute([&] { for (std::size_t i = 0; i < n; ++i) run_bow(i); }); }, 1));
    bow2 = std::min(bow2, min_seconds([&] { two.execute([&] { tbb::parallel_for(std::size_t{0}, n, run_bow); }); }, 1));
#endif
  }
#ifdef CENTRIST_HAVE_FEATURES2D
  // Agreement: the bag OpenCV computes vs our level-0 block (same words?).
  std::size_t bag_same = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<int> w;
    cb.assign(descriptors[i], w);
    std::vector<float> bag(static_cast<std::size_t>(cb.size()), 0.0f);
    std::size_t kept = 0;
    for (int x : w)
      if (x >= 0) bag[static_cast<std::size_t>(x)] += 1.0f, ++kept;
    bool equal = static_cast<int>(kept) == floats[i].rows.rows() && (kept == 0 || !bow_out[i].empty());
    for (int k = 0; k < cb.size() && equal; ++k)
      equal = std::abs(bow_out[i].at<float>(0, k) * static_cast<float>(kept) - bag[static_cast<std::size_t>(k)]) < 1e-3f;
    bag_same += equal ? 1 : 0;
  }
  rows.push_back({"assign + pyramid on given descriptors, 1 thread", per_image(assign1, n),
                  "cv::BOWImgDescriptorExtractor + BFMatcher (bag only)", per_image(bow1, n)});
  rows.push_back({"assign + pyramid on given descriptors, 2 threads", per_image(assign2, n),
                  "cv::BOWImgDescriptorExtractor + BFMatcher, 2 threads", per_image(bow2, n)});
#else
  std::printf("OpenCV features2d not found: the BOWImgDescriptorExtractor comparison is skipped\n");
#endif

  // 3. Fast path: re-encode a packed set on 2 threads; breakdown on one.
  codebook::PackedDescriptors set;
  for (const auto& d : descriptors) set.append(d);
  set.shrink_to_fit();
  double encode_all2 = 1e300, unpack1 = 1e300, assign_only1 = 1e300, pyramid1 = 1e300;
  std::vector<std::vector<int>> words(n);
  for (std::size_t i = 0; i < n; ++i) cb.assign(descriptors[i], words[i]);
  for (int r = 0; r < reps; ++r) {
    encode_all2 = std::min(encode_all2, min_seconds([&] { two.execute([&] { (void)ours.encode_all(set); }); }, 1));
    unpack1 = std::min(unpack1, min_seconds([&] {
      core::DenseDescriptors scratch;
      for (std::size_t i = 0; i < n; ++i) set.unpack(i, scratch);
    }, 1));
    assign_only1 = std::min(assign_only1, min_seconds([&] {
      one.execute([&] {
        std::vector<int> w;
        for (std::size_t i = 0; i < n; ++i) cb.assign(descriptors[i], w);
      });
    }, 1));
    pyramid1 = std::min(pyramid1, min_seconds([&] {
      for (std::size_t i = 0; i < n; ++i)
        ours.encode_words(words[i], descriptors[i].centres, descriptors[i].image_width, descriptors[i].image_height,
                          out_ours[i].data());
    }, 1));
  }
  const double scale_4485 = 4485.0 / static_cast<double>(n);

  // 4. Codeword map of a 256 x 256 image on one core.
  cv::Mat1b map_image;
  for (const auto& im : images) {
    const cv::Mat1b g = core::decode_gray(im.bytes, im.path);
    if (g.rows == 256 && g.cols == 256) {
      map_image = g;
      break;
    }
  }
  double mapper_build = 0, map1 = 1e300, naive_map = 0;
  codebook::CodewordMapStats map_stats;
  if (!map_image.empty()) {
    std::unique_ptr<codebook::CodewordMapper> mapper;
    mapper_build = min_seconds([&] { one.execute([&] { mapper = std::make_unique<codebook::CodewordMapper>(cb); }); }, 1);
    cv::Mat1i fast, naive;
    for (int r = 0; r < reps; ++r) map1 = std::min(map1, min_seconds([&] { one.execute([&] { fast = mapper->map(map_image, &map_stats); }); }, 1));
    naive_map = min_seconds([&] { one.execute([&] { naive = codebook::codeword_map_naive(cb, map_image); }); }, 1);
    if (cv::countNonZero(fast != naive) != 0) {
      std::fprintf(stderr, "codeword map differs from the brute force\n");
      return 1;
    }
    rows.push_back({"codeword map 256x256, 1 thread", map1, "per-pixel brute force (codeword_map_naive)", naive_map});
  }

  bench::print_markdown(std::cout, rows);
  std::printf("\n| measure | value |\n|---|---|\n");
  std::printf("| ours, 1 thread | %.0f images/s |\n", static_cast<double>(n) / ours1);
  std::printf("| ours, 2 threads | %.0f images/s |\n", static_cast<double>(n) / ours2);
  std::printf("| straightforward, 1 thread | %.0f images/s |\n", static_cast<double>(n) / straight1);
  std::printf("| straightforward, 2 threads | %.0f images/s |\n", static_cast<double>(n) / straight2);
  std::printf("| codeword agreement, ours vs straightforward (float GEMM) | %.4f%% of %zu patches |\n",
              100.0 * static_cast<double>(same) / static_cast<double>(std::max<std::size_t>(total, 1)), total);
#ifdef CENTRIST_HAVE_FEATURES2D
  std::printf("| images whose OpenCV bag equals our level-0 histogram | %zu of %zu |\n", bag_same, n);
#endif
  std::printf("| re-encode packed descriptors, 2 threads, all 4485 images (scaled from %zu) | %.2f s |\n", n,
              encode_all2 * scale_4485);
  std::printf("| ... one thread: unpack / assign / pyramid, per image | %.1f / %.1f / %.1f us |\n",
              1e6 * per_image(unpack1, n), 1e6 * per_image(assign_only1, n), 1e6 * per_image(pyramid1, n));
  std::printf("| pyramid share of re-encoding (1 thread) | %.2f%% |\n",
              100.0 * pyramid1 / (unpack1 + assign_only1 + pyramid1));
  std::printf("| packed descriptors in memory | %.1f MB for %zu patches (%.0f bytes/patch; all of 15-scene: ~%.0f MB) |\n",
              set.memory_bytes() / 1e6, set.patch_count(), static_cast<double>(set.memory_bytes()) / set.patch_count(),
              set.memory_bytes() / 1e6 * scale_4485);
  if (!map_image.empty()) {
    std::printf("| codeword map 256x256, 1 thread | %.1f ms (mapper built once in %.1f ms; %zu of %zu windows re-checked exactly) |\n",
                1e3 * map1, 1e3 * mapper_build, map_stats.fallbacks, map_stats.windows);
  }
  if (args.json) bench::write_json(*args.json, rows);
  return 0;
}
