// Bag-of-words encoding speed on 15-scene, side by side in
// one run on the same images and the same K = 200 codebook:
//
//  1. the whole pipeline per image (JPEG decode, dense CENTRIST, exact
//     nearest-codeword assignment, level-2 pyramid): ours against a
//     straightforward pipeline (cv::imdecode, the naive per-patch CENTRIST
//     loop, brute-force assignment as one Eigen GEMM ||x||^2 - 2 x.c + ||c||^2,
//     each patch counted in the pyramid blocks whose rectangle contains it),
//     on 1 and 2 threads;
//  2. assignment + histogram on the same descriptors: ours (assignment and
//     pyramid) against OpenCV's cv::BOWImgDescriptorExtractor with a
//     cv::BFMatcher (NORM_L2, the same centres, a plain bag without pyramid;
//     it gets the patches already preprocessed as float rows);
//  3. assignment + pyramid with a K = 200 HIK codebook against the same with
//     the Euclidean one (one thread);
//  4. the experiment's fast path: re-encoding a whole PackedDescriptors set
//     (descriptors in memory) on 2 threads, with the share of the pyramid;
//  5. a codeword map of a 256 x 256 image on one core, against the per-pixel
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
#include <functional>
#include <iostream>
#include <memory>
#include <stdexcept>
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
#include "core/file_bytes.hpp"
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
// the pyramid blocks containing each patch by a test of each block's
// rectangle, per-level normalisation.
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
    const std::vector<core::PyramidBlock> blocks = core::pyramid_blocks(params_.levels, d.image_width, d.image_height);
    std::vector<float> v(codebook::bow_dimension(k_, params_.levels), 0.0f);
    for (std::size_t i = 0; i < d.count(); ++i) {
      if (words[i] < 0) continue;
      for (std::size_t b = 0; b < blocks.size(); ++b)
        if (blocks[b].rect.contains(d.centres[i])) v[b * static_cast<std::size_t>(k_) + static_cast<std::size_t>(words[i])] += 1.0f;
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

// Fastest of `reps` runs of f() inside `arena`.
template <class F>
double timed(tbb::task_arena& arena, int reps, F&& f) {
  double best = 1e300;
  for (int r = 0; r < reps; ++r) best = std::min(best, min_seconds([&] { arena.execute(f); }, 1));
  return best;
}

// Fastest of `reps` runs of each of `runs`, which alternate within each
// repetition (ours and the peer under the same load).
std::vector<double> alternating(int reps, const std::vector<std::function<void()>>& runs) {
  std::vector<double> best(runs.size(), 1e300);
  for (int r = 0; r < reps; ++r)
    for (std::size_t k = 0; k < runs.size(); ++k) best[k] = std::min(best[k], min_seconds(runs[k], 1));
  return best;
}

// The stages of the comparison (file comment), sharing the images and codebooks.
class EncodeComparison {
 public:
  EncodeComparison(std::vector<Image> images, int reps)
      : images_(std::move(images)), n_(images_.size()), reps_(reps), cb_(train(codebook::CodebookKernel::euclidean)),
        cb_hik_(train(codebook::CodebookKernel::hik)), ours_(cb_, params_), straight_(cb_, params_) {
    std::printf("# BoW encoding: %zu 15-scene images, K = %d (%s, %s patches), level-%d pyramid (%zu dims)\n\n", n_,
                cb_.size(), codebook::to_string(cb_.kernel()).c_str(),
                codebook::to_string(cb_.patch_params().normalization).c_str(), params_.levels, ours_.dimension());
    descriptors_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) descriptors_[i] = core::dense_centrist(decode(i));
  }

  void whole_pipeline();
  void given_descriptors();
  void hik_codebook();
  void packed_set();
  void codeword_map();
  void print_summary() const;
  const std::vector<ComparisonRow>& rows() const { return rows_; }

 private:
  cv::Mat1b decode(std::size_t i) const { return core::decode_gray(images_[i].bytes, images_[i].path); }
  // A K = 200 codebook (the paper's size) trained on 100 of the images.
  codebook::Codebook train(codebook::CodebookKernel kernel) const {
    codebook::CodebookTrainingParams tp;
    tp.kmeans.k = 200;
    tp.kmeans.kernel = kernel;
    tp.kmeans.max_iterations = 15;
    tp.kmeans.seed = 4;
    std::vector<std::filesystem::path> train;
    for (std::size_t i = 0; i < std::min<std::size_t>(100, n_); ++i) train.push_back(images_[i].path);
    return codebook::train_codebook(train, tp).codebook;
  }
  // f(i) for every image, one after another / in parallel, inside `arena`.
  std::function<void()> sequential(tbb::task_arena& arena, std::function<void(std::size_t)> f) const {
    return [this, &arena, f] { arena.execute([&] { for (std::size_t i = 0; i < n_; ++i) f(i); }); };
  }
  std::function<void()> parallel(tbb::task_arena& arena, std::function<void(std::size_t)> f) const {
    return [this, &arena, f] { arena.execute([&] { tbb::parallel_for(std::size_t{0}, n_, f); }); };
  }

  std::vector<Image> images_;
  std::size_t n_;
  int reps_;
  codebook::Codebook cb_, cb_hik_;
  codebook::BowParams params_;
  codebook::BowEncoder ours_;
  StraightforwardEncoder straight_;
  std::vector<core::DenseDescriptors> descriptors_;
  tbb::task_arena one_{1}, two_{2};
  std::vector<ComparisonRow> rows_;
  // Measures for the summary.
  double ours1_ = 0, ours2_ = 0, straight1_ = 0, straight2_ = 0;
  std::size_t same_ = 0, total_ = 0, bag_same_ = 0;
  double encode_all2_ = 0, unpack1_ = 0, assign_only1_ = 0, pyramid1_ = 0, hik1_ = 0, euclid1_ = 0;
  std::size_t set_bytes_ = 0, set_patches_ = 0;
  double mapper_build_ = 0, map1_ = 0;
  codebook::CodewordMapStats map_stats_;
};

// 1. Whole pipeline, one thread then two; agreement of the two pipelines'
// codewords (float GEMM vs exact integers).
void EncodeComparison::whole_pipeline() {
  std::vector<std::vector<float>> out_ours(n_), out_straight(n_);
  std::vector<std::vector<int>> words_straight(n_);
  const auto run_ours = [&](std::size_t i) {
    std::vector<int> words;
    out_ours[i].resize(ours_.dimension());
    ours_.encode(core::dense_centrist(decode(i)), out_ours[i].data(), words);
  };
  const auto run_straight = [&](std::size_t i) { out_straight[i] = straight_.encode(images_[i].bytes, &words_straight[i]); };
  const std::vector<double> t = alternating(reps_, {sequential(one_, run_ours), sequential(one_, run_straight),
                                                    parallel(two_, run_ours), parallel(two_, run_straight)});
  ours1_ = t[0];
  straight1_ = t[1];
  ours2_ = t[2];
  straight2_ = t[3];
  for (std::size_t i = 0; i < n_; ++i) {
    std::vector<int> w;
    cb_.assign(descriptors_[i], w);
    for (std::size_t p = 0; p < w.size(); ++p) {
      total_ += 1;
      same_ += w[p] == words_straight[i][p] ? 1 : 0;
    }
  }
  rows_.push_back({"encode image (decode+CENTRIST+assign+pyramid), 1 thread", per_image(ours1_, n_),
                   "straightforward (imdecode, naive CENTRIST, GEMM brute force, block rectangles)",
                   per_image(straight1_, n_)});
  rows_.push_back({"encode image, 2 threads", per_image(ours2_, n_), "straightforward, 2 threads", per_image(straight2_, n_)});
}

// 2. Assignment + histogram on the same descriptors, against OpenCV's bag.
void EncodeComparison::given_descriptors() {
  std::vector<std::vector<float>> out(n_, std::vector<float>(ours_.dimension()));
  const auto run_assign = [&](std::size_t i) {
    std::vector<int> words;
    ours_.encode(descriptors_[i], out[i].data(), words);
  };
#ifdef CENTRIST_HAVE_FEATURES2D
  std::vector<FloatPatches> floats(n_);
  for (std::size_t i = 0; i < n_; ++i) floats[i] = float_patches(descriptors_[i], cb_.patch_params());
  const cv::Mat vocabulary(cb_.size(), codebook::kPatchDims, CV_32F, const_cast<float*>(cb_.centres().data()));
  std::vector<cv::Mat> bow_out(n_);
  const auto run_bow = [&](std::size_t i) {
    cv::BOWImgDescriptorExtractor bow(cv::BFMatcher::create(cv::NORM_L2));
    bow.setVocabulary(vocabulary);
    if (floats[i].rows.rows() == 0) return;  // every patch uniform: OpenCV refuses empty input
    const cv::Mat desc(static_cast<int>(floats[i].rows.rows()), codebook::kPatchDims, CV_32F, floats[i].rows.data());
    bow.compute(desc, bow_out[i]);
  };
  const std::vector<double> t = alternating(reps_, {sequential(one_, run_assign), sequential(one_, run_bow),
                                                    parallel(two_, run_assign), parallel(two_, run_bow)});
  const double assign1 = t[0], bow1 = t[1], assign2 = t[2], bow2 = t[3];
  // Agreement: the bag OpenCV computes vs our level-0 block (same words?).
  for (std::size_t i = 0; i < n_; ++i) {
    std::vector<int> w;
    cb_.assign(descriptors_[i], w);
    std::vector<float> bag(static_cast<std::size_t>(cb_.size()), 0.0f);
    std::size_t kept = 0;
    for (int x : w)
      if (x >= 0) bag[static_cast<std::size_t>(x)] += 1.0f, ++kept;
    bool equal = static_cast<int>(kept) == floats[i].rows.rows() && (kept == 0 || !bow_out[i].empty());
    for (int k = 0; k < cb_.size() && equal; ++k)
      equal = std::abs(bow_out[i].at<float>(0, k) * static_cast<float>(kept) - bag[static_cast<std::size_t>(k)]) < 1e-3f;
    bag_same_ += equal ? 1 : 0;
  }
  rows_.push_back({"assign + pyramid on given descriptors, 1 thread", per_image(assign1, n_),
                   "cv::BOWImgDescriptorExtractor + BFMatcher (bag only)", per_image(bow1, n_)});
  rows_.push_back({"assign + pyramid on given descriptors, 2 threads", per_image(assign2, n_),
                   "cv::BOWImgDescriptorExtractor + BFMatcher, 2 threads", per_image(bow2, n_)});
#else
  (void)run_assign;
  std::printf("OpenCV features2d not found: the BOWImgDescriptorExtractor comparison is skipped\n");
#endif
}

// 3. The same descriptors through a HIK codebook, against the Euclidean one.
void EncodeComparison::hik_codebook() {
  const codebook::BowEncoder hik(cb_hik_, params_);
  std::vector<float> out(ours_.dimension());
  std::vector<int> words;
  const std::vector<double> t =
      alternating(reps_, {sequential(one_, [&](std::size_t i) { hik.encode(descriptors_[i], out.data(), words); }),
                          sequential(one_, [&](std::size_t i) { ours_.encode(descriptors_[i], out.data(), words); })});
  hik1_ = t[0];
  euclid1_ = t[1];
  rows_.push_back({"assign + pyramid, HIK codebook K=200, 1 thread", per_image(hik1_, n_),
                   "ours, Euclidean codebook K=200", per_image(euclid1_, n_)});
}

// 4. Fast path: re-encode a packed set on 2 threads; breakdown on one.
void EncodeComparison::packed_set() {
  codebook::PackedDescriptors set;
  for (const auto& d : descriptors_) set.append(d);
  set.shrink_to_fit();
  set_bytes_ = set.memory_bytes();
  set_patches_ = set.patch_count();
  std::vector<std::vector<int>> words(n_);
  for (std::size_t i = 0; i < n_; ++i) cb_.assign(descriptors_[i], words[i]);
  std::vector<float> out(ours_.dimension());
  core::DenseDescriptors scratch;
  std::vector<int> w;
  const std::vector<double> t = alternating(
      reps_, {[&] { two_.execute([&] { (void)ours_.encode_all(set); }); },
              sequential(one_, [&](std::size_t i) { set.unpack(i, scratch); }),
              sequential(one_, [&](std::size_t i) { cb_.assign(descriptors_[i], w); }),
              sequential(one_, [&](std::size_t i) {
                const auto& d = descriptors_[i];
                ours_.encode_words(words[i], d.centres, d.image_width, d.image_height, out.data());
              })});
  encode_all2_ = t[0];
  unpack1_ = t[1];
  assign_only1_ = t[2];
  pyramid1_ = t[3];
}

// 5. Codeword map of a 256 x 256 image on one core, against the per-pixel brute force.
void EncodeComparison::codeword_map() {
  cv::Mat1b image;
  for (std::size_t i = 0; i < n_ && image.empty(); ++i) {
    const cv::Mat1b g = decode(i);
    if (g.rows == 256 && g.cols == 256) image = g;
  }
  if (image.empty()) return;
  std::unique_ptr<codebook::CodewordMapper> mapper;
  mapper_build_ = timed(one_, 1, [&] { mapper = std::make_unique<codebook::CodewordMapper>(cb_); });
  cv::Mat1i fast, naive;
  map1_ = timed(one_, reps_, [&] { fast = mapper->map(image, &map_stats_); });
  const double naive_map = timed(one_, 1, [&] { naive = codebook::codeword_map_naive(cb_, image); });
  if (cv::countNonZero(fast != naive) != 0) throw std::runtime_error("codeword map differs from the brute force");
  rows_.push_back({"codeword map 256x256, 1 thread", map1_, "per-pixel brute force (codeword_map_naive)", naive_map});
}

void EncodeComparison::print_summary() const {
  const double scale_4485 = 4485.0 / static_cast<double>(n_);
  std::printf("\n| measure | value |\n|---|---|\n");
  std::printf("| ours, 1 thread | %.0f images/s |\n", static_cast<double>(n_) / ours1_);
  std::printf("| ours, 2 threads | %.0f images/s |\n", static_cast<double>(n_) / ours2_);
  std::printf("| straightforward, 1 thread | %.0f images/s |\n", static_cast<double>(n_) / straight1_);
  std::printf("| straightforward, 2 threads | %.0f images/s |\n", static_cast<double>(n_) / straight2_);
  std::printf("| codeword agreement, ours vs straightforward (float GEMM) | %.4f%% of %zu patches |\n",
              100.0 * static_cast<double>(same_) / static_cast<double>(std::max<std::size_t>(total_, 1)), total_);
#ifdef CENTRIST_HAVE_FEATURES2D
  std::printf("| images whose OpenCV bag equals our level-0 histogram | %zu of %zu |\n", bag_same_, n_);
#endif
  std::printf("| HIK / Euclidean codebook, assign + pyramid, 1 thread | %.2fx (%.1f / %.1f us per image) |\n",
              hik1_ / euclid1_, 1e6 * per_image(hik1_, n_), 1e6 * per_image(euclid1_, n_));
  std::printf("| nearest-codeword assignment, Euclidean, 1 thread | %.2f M patches/s |\n",
              static_cast<double>(set_patches_) / assign_only1_ / 1e6);
  std::printf("| re-encode packed descriptors, 2 threads, all 4485 images (scaled from %zu) | %.2f s |\n", n_,
              encode_all2_ * scale_4485);
  std::printf("| ... one thread: unpack / assign / pyramid, per image | %.1f / %.1f / %.1f us |\n",
              1e6 * per_image(unpack1_, n_), 1e6 * per_image(assign_only1_, n_), 1e6 * per_image(pyramid1_, n_));
  std::printf("| pyramid share of re-encoding (1 thread) | %.2f%% |\n",
              100.0 * pyramid1_ / (unpack1_ + assign_only1_ + pyramid1_));
  std::printf("| packed descriptors in memory | %.1f MB for %zu patches (%.0f bytes/patch; all of 15-scene: ~%.0f MB) |\n",
              static_cast<double>(set_bytes_) / 1e6, set_patches_,
              static_cast<double>(set_bytes_) / static_cast<double>(set_patches_),
              static_cast<double>(set_bytes_) / 1e6 * scale_4485);
  if (map1_ > 0)
    std::printf("| codeword map 256x256, 1 thread | %.1f ms (mapper built once in %.1f ms; %zu of %zu windows re-checked exactly) |\n",
                1e3 * map1_, 1e3 * mapper_build_, map_stats_.fallbacks, map_stats_.windows);
}

}  // namespace

int main(int argc, char** argv) try {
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
  bench::print_machine(std::cout);
  const auto root = bench::scene15_or_skip("bench_encode_compare", args);
  if (!root) return 0;
  std::vector<Image> images;
  for (const auto& f : bench::scene15_sample(*root, n_images)) images.push_back({f, core::read_file_bytes(f, "an image")});
  EncodeComparison c(std::move(images), reps);
  c.whole_pipeline();
  c.given_descriptors();
  c.hik_codebook();
  c.packed_set();
  c.codeword_map();
  bench::print_markdown(std::cout, c.rows());
  c.print_summary();
  if (args.json) bench::write_json(*args.json, c.rows());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_encode_compare: %s\n", e.what());
  return 1;
}
