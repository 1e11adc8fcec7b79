// The measurements behind `centrist bench`: each stage of the pipeline run
// on a sample of the user's images, through the project's libraries, under
// several TBB thread counts, with warm-up runs, repetitions and the peak
// resident memory of every run.
//
//   BenchParams p;                                   // all stages, 300 images, repeat 3
//   p.threads = {1, 2};
//   const BenchSample sample = load_bench_sample(core::scan_dataset(root), p, progress);
//   const BenchResult r = run_bench(sample, p, progress);
//   for (const StageResult& s : r.stages) use(s.runs[0].seconds);   // one entry per repetition
//
// Stages and what one run of each measures (the inputs are prepared once,
// untimed, before the runs; files are read into memory first, so no stage
// measures the disk):
//   decode    core::decode_gray + core::prepare_image (working resolution) of every sample image's file bytes
//   describe  core::dense_centrist of every decoded image
//   codebook  codebook::train_codebook_packed on the training half
//             (patch sample + k-means, the CLI's default HIK codebook)
//   encode    BowEncoder (level-2 pyramid) of every image's descriptors
//             (unpacking the stored descriptors, assignment, pyramid)
//   train     HikSvm training on the training half's BoW vectors
//   predict   HikSvm prediction of every test image
//   pact      core::SpatialPact::describe of every decoded image (L = 2,
//             PCA basis fitted during preparation on the training half)
// Per-image stages run one TBB task per image and record each image's
// latency; codebook and train are whole-set operations (no latency).
//
// Order: for each stage, the warm-up runs (one per thread count), then the
// repetitions, each running every thread count in turn, so that the thread
// counts are compared side by side under the same machine load.
// Memory: before each measured run the process's high-water mark is reset
// (peak_memory.hpp); the run records the mark after it and the resident size
// before it (the prepared inputs: the file bytes, the gray images, ~155
// bytes per patch of packed descriptors, the BoW vectors).
// Cost: the stage work times (warm-up + repeat) times the number of thread
// counts, plus one preparation pass: with the defaults on 15-scene (300
// images, threads 1 and 2) about 25 s on 2 loaded cores, of which the
// codebook's k-means is more than half. Memory: the prepared inputs (about
// 215 MB for 300 15-scene images) plus the largest stage's working set
// (k-means: ~115 MB more).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/dataset.hpp"
#include "core/image_input.hpp"
#include "core/progress.hpp"

namespace centrist::pipeline {

enum class BenchStage { decode, describe, codebook, encode, train, predict, pact, deploy };

/// "decode", "describe", "codebook", "encode", "train", "predict", "pact", "deploy".
std::string to_string(BenchStage stage);
/// @throws std::invalid_argument naming the valid stages for another name.
BenchStage bench_stage_from_string(std::string_view name);
/// Every stage, in pipeline order.
const std::vector<BenchStage>& all_bench_stages();
/// One line saying what a run of the stage measures.
std::string describe_stage(BenchStage stage);

/// Parses "decode,encode,...": the named stages in pipeline order (repeats
/// ignored). @throws std::invalid_argument for an unknown or empty name.
std::vector<BenchStage> parse_bench_stages(std::string_view list);
/// Parses "1,2,4" (ascending order, repeats ignored).
/// @throws std::invalid_argument for a count below 1 or not a number.
std::vector<int> parse_thread_counts(std::string_view list);

struct BenchParams {
  std::vector<BenchStage> stages = all_bench_stages();
  std::vector<int> threads{1};   ///< TBB thread counts, each run in turn (the CLI: 1 and all cores)
  int repeat = 3;                ///< measured runs per stage and thread count (our choice: a median and a spread)
  int warmup = 1;                ///< unrecorded runs per stage and thread count first (our choice)
  std::size_t images = 300;      ///< sample size, round-robin over the classes (0: all); our choice: 20 per 15-scene class, ~25 s in all
  int words = 200;               ///< codebook size (Wu & Rehg IV-E: 200)
  bool hik_codebook = true;      ///< HIK k-means (the CLI's default), else Euclidean
  double sample = 0.25;          ///< fraction of the training images' patches clustered (SPEC 4: 1/4)
  std::uint64_t seed = 0;
  /// deploy: the model file to load (empty: a bag-of-words model of the sample).
  std::filesystem::path model;
  /// @throws std::invalid_argument for no stage, a thread count < 1,
  ///         repeat < 1, warmup < 0, words < 2 or sample outside (0, 1].
  void validate() const;
  bool needs(BenchStage stage) const;
};

/// The images a bench runs on, read into memory.
struct BenchSample {
  std::filesystem::path root;
  std::vector<std::string> class_names;
  std::vector<std::filesystem::path> files;    ///< round-robin over the classes
  std::vector<int> labels;
  std::vector<std::vector<unsigned char>> bytes;
  /// Indices into files: within each class, the 1st, 3rd, ... sample image
  /// trains (codebook, PCA, SVM), the others are tested (predict).
  std::vector<std::size_t> train;
  std::vector<std::size_t> test;
  /// Files left out (unreadable, not decodable or too small), with the problem.
  std::vector<std::string> skipped;
  core::ImageParams image;  ///< how the stages read the images: the sample's median resolution, the smallest usable side
  std::size_t total_bytes() const;
};

/// Picks params.images images round-robin over the classes of `data`
/// (classes and files in byte order), reads and decodes each once to check
/// it (unusable ones are skipped and listed), and splits them into training
/// and test images.
/// @throws InputError when no image is usable; std::invalid_argument when
///         train or predict is asked for and a class has fewer than two
///         usable sample images.
BenchSample load_bench_sample(const core::Dataset& data, const BenchParams& params,
                              Progress& progress = no_progress());

/// The measurements of one stage at one thread count.
struct StageRun {
  int threads = 1;
  std::vector<double> seconds;    ///< wall time of each repetition
  std::vector<double> latencies;  ///< seconds per image, all repetitions (empty for whole-set stages)
  std::optional<std::size_t> peak_bytes;    ///< largest high-water mark over the repetitions
  std::optional<std::size_t> growth_bytes;  ///< largest (high-water mark - resident size at the start)
};

struct StageResult {
  BenchStage stage = BenchStage::decode;
  std::size_t images = 0;   ///< images one run processes
  std::size_t patches = 0;  ///< patches one run processes (0: not counted in patches)
  bool per_image = true;    ///< latencies recorded
  std::vector<StageRun> runs;  ///< in BenchParams::threads order
};

struct BenchResult {
  std::vector<StageResult> stages;  ///< in BenchParams::stages order
  bool memory_reset = false;        ///< the high-water mark could be reset before each run
  double prepare_seconds = 0.0;     ///< untimed preparation of the stage inputs
  std::size_t sample_patches = 0;   ///< dense patches of all sample images
  std::size_t codebook_patches = 0; ///< patches clustered by one codebook run
};

/// Prepares the inputs the stages need, then measures every stage (see the
/// file comment). Cancelled from `progress` propagates.
/// @throws std::invalid_argument for invalid params or a sample too small
///         for the codebook (fewer patches than words).
BenchResult run_bench(const BenchSample& sample, const BenchParams& params, Progress& progress = no_progress());

}  // namespace centrist::pipeline
