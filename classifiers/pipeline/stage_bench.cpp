#include "classifiers/pipeline/stage_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <memory>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "classifiers/hik_svm.hpp"
#include "classifiers/pipeline/model.hpp"
#include "codebook/bow_encoder.hpp"
#include "codebook/cache_packed_descriptors.hpp"
#include "codebook/cache_sample_patches.hpp"
#include "core/dense_grid.hpp"
#include "core/errors.hpp"
#include "core/file_bytes.hpp"
#include "core/model_file.hpp"
#include "core/image_input.hpp"
#include "core/pact_levels.hpp"
#include "core/clock.hpp"
#include "core/peak_memory.hpp"
#include "core/random.hpp"
#include "core/spatial_pact.hpp"

namespace centrist::pipeline {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using kernels::RowMatrixXf;

namespace {

constexpr std::string_view kStageNames[] = {"decode", "describe", "codebook", "encode", "train", "predict", "pact", "deploy"};


std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return std::string(s.substr(first, last - first + 1));
}

std::vector<std::string> split_commas(std::string_view list) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = list.find(',', start);
    parts.push_back(trim(list.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return parts;
}

// Lets library calls inside a measured run be cancelled without drawing
// their own progress: every call only gives the outer sink a chance to
// throw Cancelled (advance(0) adds nothing to its count).
class CancelOnly final : public Progress {
 public:
  explicit CancelOnly(Progress& outer) : outer_(outer) {}
  void begin(std::string_view, std::size_t) override { outer_.advance(0); }
  void advance(std::size_t) override { outer_.advance(0); }
  void end(std::string_view) override {}
  void note(std::string_view) override {}

 private:
  Progress& outer_;
};

// Runs f(i) for i in [0, n), one TBB task per image, recording each call's
// wall time into `latencies` (when not null) in image order.
template <class F>
void for_each_image(std::size_t n, std::vector<double>* latencies, Progress& cancel, F&& f) {
  std::vector<double> local(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      cancel.advance(0);
      const auto start = Clock::now();
      f(i);
      local[i] = core::seconds_since(start);
    }
  });
  if (latencies) latencies->insert(latencies->end(), local.begin(), local.end());
}

codebook::CodebookTrainingParams codebook_params(const BenchParams& p) {
  // The seeds of classifiers/pipeline.cpp (train_model), so the bench
  // clusters what `centrist train` would.
  codebook::CodebookTrainingParams cp;
  cp.kmeans.k = p.words;
  cp.kmeans.kernel = p.hik_codebook ? codebook::CodebookKernel::hik : codebook::CodebookKernel::euclidean;
  cp.sample.fraction = p.sample;
  cp.sample.seed = core::derive_seed(p.seed, 1);
  cp.kmeans.seed = core::derive_seed(p.seed, 2);
  return cp;
}

// The inputs of the stages, prepared once before any measured run.
struct Prepared {
  std::vector<cv::Mat1b> gray;
  codebook::PackedDescriptors packed;
  codebook::Codebook codebook;
  std::unique_ptr<codebook::BowEncoder> encoder;
  RowMatrixXf train_x, test_x;
  std::vector<int> train_y;
  classifiers::HikSvm svm;
  core::SpatialPact pact;
  std::string model_bytes;            // deploy: a model file's bytes
  std::vector<cv::Mat1b> test_images;  // deploy: the test images as decoded (before the model prepares them)
};

bool needs_any(const BenchParams& p, std::initializer_list<BenchStage> stages) {
  return std::any_of(stages.begin(), stages.end(), [&](BenchStage s) { return p.needs(s); });
}

RowMatrixXf rows_of(const RowMatrixXf& x, const std::vector<std::size_t>& rows) {
  RowMatrixXf out(static_cast<Eigen::Index>(rows.size()), x.cols());
  for (std::size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = x.row(static_cast<Eigen::Index>(rows[i]));
  return out;
}

// The deploy stage's model bytes (the given file, or a bag-of-words model
// of the prepared codebook and SVM) and its test images as decoded.
void prepare_deploy(const BenchSample& sample, const BenchParams& params, Prepared& in) {
  if (params.model.empty()) {
    codebook::Codebook words = in.codebook;
    words.set_resolution(sample.image.resolution);
    in.model_bytes = Model::bag_of_words(codebook::BowEncoder(words), classifiers::AnyClassifier(in.svm),
                                         sample.class_names, ModelProvenance{})
                         .to_bytes();
  } else {
    in.model_bytes = core::read_whole_file(params.model);
  }
  for (const std::size_t i : sample.test) in.test_images.push_back(core::decode_gray(sample.bytes[i], sample.files[i]));
}

Prepared prepare(const BenchSample& sample, const BenchParams& params, BenchResult& result, Progress& progress) {
  Prepared in;
  const std::size_t n = sample.files.size();
  // Deploy without --model measures a model made of this run's codebook and SVM.
  const bool own_model = params.needs(BenchStage::deploy) && params.model.empty();
  const bool gray = needs_any(params, {BenchStage::describe, BenchStage::codebook, BenchStage::encode,
                                       BenchStage::train, BenchStage::predict, BenchStage::pact}) ||
                    own_model;
  const bool packed =
      needs_any(params, {BenchStage::codebook, BenchStage::encode, BenchStage::train, BenchStage::predict}) || own_model;
  const bool codebook = needs_any(params, {BenchStage::encode, BenchStage::train, BenchStage::predict}) || own_model;
  const bool features = needs_any(params, {BenchStage::train, BenchStage::predict}) || own_model;

  if (gray) {
    in.gray.resize(n);
    ProgressTask task(progress, "bench: decoding the sample", n);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      in.gray[i] = core::prepare_image(core::decode_gray(sample.bytes[i], sample.files[i]), sample.image, sample.files[i]);
      task.advance();
    });
  }
  const core::DenseParams dense;
  for (const cv::Mat1b& g : in.gray)
    result.sample_patches += static_cast<std::size_t>(core::patches_along(g.cols, dense)) *
                             static_cast<std::size_t>(core::patches_along(g.rows, dense));
  if (packed) {
    // Described in chunks so that only one chunk of full descriptors
    // (0.5 MB per image) is held beside the packed set.
    ProgressTask task(progress, "bench: describing the sample", n);
    constexpr std::size_t chunk = 64;
    std::vector<core::DenseDescriptors> part;
    for (std::size_t first = 0; first < n; first += chunk) {
      const std::size_t count = std::min(chunk, n - first);
      part.assign(count, {});
      tbb::parallel_for(std::size_t{0}, count, [&](std::size_t k) {
        part[k] = core::dense_centrist(in.gray[first + k], dense);
        task.advance();
      });
      for (const auto& d : part) in.packed.append(d);
    }
    in.packed.shrink_to_fit();
  }
  if (codebook) {
    in.codebook = codebook::train_codebook_packed(in.packed, sample.train, codebook_params(params), progress).codebook;
    in.encoder = std::make_unique<codebook::BowEncoder>(in.codebook, codebook::BowParams{}, codebook::AssignOptions{});
  }
  if (features) {
    const RowMatrixXf all = in.encoder->encode_all(in.packed, progress);
    in.train_x = rows_of(all, sample.train);
    in.test_x = rows_of(all, sample.test);
    for (const std::size_t i : sample.train) in.train_y.push_back(sample.labels[i]);
  }
  if (params.needs(BenchStage::predict) || own_model) {
    in.svm = classifiers::train_hik_svm(in.train_x, in.train_y, static_cast<int>(sample.class_names.size()),
                                        classifiers::HikSvmParams{}, progress);
  }
  if (params.needs(BenchStage::pact)) {
    const core::PactParams pact_params;
    std::vector<std::size_t> taken(sample.class_names.size(), 0);
    std::vector<cv::Mat1b> pca_images;
    for (const std::size_t i : sample.train) {
      auto& t = taken[static_cast<std::size_t>(sample.labels[i])];
      if (t < static_cast<std::size_t>(pact_params.pca_images_per_class)) {
        pca_images.push_back(in.gray[i]);
        ++t;
      }
    }
    in.pact = core::SpatialPact::train(pca_images, pact_params, progress);
  }
  if (params.needs(BenchStage::deploy)) prepare_deploy(sample, params, in);
  return in;
}

// One run of a stage. Returns nothing: the work's outputs are dropped at
// the end of the run (inside the measured time, as a pipeline would once
// the next stage has them).
// The deploy stage's run: load and first prediction, timed and returned;
// then the steady latencies of every test image.
double run_deploy(const BenchParams& params, const Prepared& in, std::vector<double>* latencies, Progress& cancel) {
  const auto start = Clock::now();
  const Model model = Model::from_bytes(in.model_bytes, params.model.empty() ? "bench model" : params.model);
  (void)model.predict(in.test_images.front());
  const double seconds = core::seconds_since(start);
  for_each_image(in.test_images.size(), latencies, cancel,
                 [&](std::size_t j) { (void)model.predict(in.test_images[j]); });
  return seconds;
}

// One run of a stage; returns the run's time when it is not the whole call (deploy).
std::optional<double> run_stage(BenchStage stage, const BenchSample& sample, const BenchParams& params,
                                const Prepared& in, StageResult& out, std::vector<double>* latencies, Progress& cancel) {
  const std::size_t n = sample.files.size();
  switch (stage) {
    case BenchStage::decode:
      for_each_image(n, latencies, cancel, [&](std::size_t i) {
        const cv::Mat1b g = core::prepare_image(core::decode_gray(sample.bytes[i], sample.files[i]), sample.image, sample.files[i]);
        (void)g;
      });
      break;
    case BenchStage::describe: {
      const core::DenseParams dense;
      for_each_image(n, latencies, cancel, [&](std::size_t i) {
        const core::DenseDescriptors d = core::dense_centrist(in.gray[i], dense);
        (void)d;
      });
      break;
    }
    case BenchStage::codebook: {
      const codebook::KMeansResult r =
          codebook::train_codebook_packed(in.packed, sample.train, codebook_params(params), cancel);
      out.patches = r.codebook.training_info().patches;
      break;
    }
    case BenchStage::encode: {
      struct Scratch {
        core::DenseDescriptors d;
        std::vector<int> words;
      };
      tbb::enumerable_thread_specific<Scratch> scratch;
      RowMatrixXf features(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(in.encoder->dimension()));
      for_each_image(n, latencies, cancel, [&](std::size_t i) {
        Scratch& s = scratch.local();
        in.packed.unpack(i, s.d);
        in.encoder->encode(s.d, features.row(static_cast<Eigen::Index>(i)).data(), s.words);
      });
      break;
    }
    case BenchStage::train: {
      const classifiers::HikSvm svm = classifiers::train_hik_svm(
          in.train_x, in.train_y, static_cast<int>(sample.class_names.size()), classifiers::HikSvmParams{}, cancel);
      (void)svm;
      break;
    }
    case BenchStage::predict: {
      std::vector<int> predicted(sample.test.size());
      for_each_image(sample.test.size(), latencies, cancel,
                     [&](std::size_t j) { predicted[j] = in.svm.predict(in.test_x.row(static_cast<Eigen::Index>(j)).data()); });
      break;
    }
    case BenchStage::pact: {
      RowMatrixXf features(static_cast<Eigen::Index>(n), in.pact.dimension());
      for_each_image(n, latencies, cancel,
                     [&](std::size_t i) { in.pact.describe(in.gray[i], features.row(static_cast<Eigen::Index>(i)).data()); });
      break;
    }
    case BenchStage::deploy: return run_deploy(params, in, latencies, cancel);
  }
  return std::nullopt;
}

}  // namespace

std::string to_string(BenchStage stage) { return std::string(kStageNames[static_cast<int>(stage)]); }

BenchStage bench_stage_from_string(std::string_view name) {
  for (const BenchStage s : all_bench_stages())
    if (kStageNames[static_cast<int>(s)] == name) return s;
  std::string valid;
  for (const auto& n : kStageNames) valid += (valid.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("unknown stage '" + std::string(name) + "' (stages: " + valid + ")");
}

const std::vector<BenchStage>& all_bench_stages() {
  static const std::vector<BenchStage> stages{BenchStage::decode, BenchStage::describe, BenchStage::codebook,
                                              BenchStage::encode, BenchStage::train,    BenchStage::predict,
                                              BenchStage::pact,   BenchStage::deploy};
  return stages;
}

std::string describe_stage(BenchStage stage) {
  switch (stage) {
    case BenchStage::decode: return "core::decode_gray + prepare_image (working resolution) of the file bytes (in memory)";
    case BenchStage::describe: return "core::dense_centrist, 16x16 patches every 8 px";
    case BenchStage::codebook: return "codebook::train_codebook_packed on the training images (sample + k-means)";
    case BenchStage::encode: return "codebook::BowEncoder, level-2 pyramid (unpack, assign, pyramid)";
    case BenchStage::train: return "classifiers::HikSvm training, one-vs-rest, on the training images";
    case BenchStage::predict: return "classifiers::HikSvm::predict of the test images";
    case BenchStage::pact: return "core::SpatialPact::describe, L = 2, 40 components";
    case BenchStage::deploy:
      return "Model::from_bytes + the first prediction (run time); Model::predict of each test image (latency)";
  }
  return {};
}

std::vector<BenchStage> parse_bench_stages(std::string_view list) {
  std::vector<bool> wanted(all_bench_stages().size(), false);
  for (const std::string& name : split_commas(list)) {
    if (name.empty()) throw std::invalid_argument("--stages: empty stage name in '" + std::string(list) + "'");
    wanted[static_cast<std::size_t>(bench_stage_from_string(name))] = true;
  }
  std::vector<BenchStage> stages;
  for (const BenchStage s : all_bench_stages())
    if (wanted[static_cast<std::size_t>(s)]) stages.push_back(s);
  return stages;
}

std::vector<int> parse_thread_counts(std::string_view list) {
  std::vector<int> counts;
  for (const std::string& part : split_commas(list)) {
    std::size_t used = 0;
    long value = 0;
    try {
      value = std::stol(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (part.empty() || used != part.size())
      throw std::invalid_argument("--threads: '" + part + "' is not a thread count (expected e.g. 1,2,4)");
    if (value < 1 || value > 1024)
      throw std::invalid_argument("--threads: " + part + " is not a thread count between 1 and 1024");
    counts.push_back(static_cast<int>(value));
  }
  std::sort(counts.begin(), counts.end());
  counts.erase(std::unique(counts.begin(), counts.end()), counts.end());
  return counts;
}

void BenchParams::validate() const {
  if (stages.empty()) throw std::invalid_argument("bench: no stage to measure");
  if (threads.empty()) throw std::invalid_argument("bench: no thread count");
  for (const int t : threads)
    if (t < 1) throw std::invalid_argument("bench: thread counts must be at least 1, got " + std::to_string(t));
  if (repeat < 1) throw std::invalid_argument("bench: --repeat must be at least 1, got " + std::to_string(repeat));
  if (warmup < 0) throw std::invalid_argument("bench: --warmup must be at least 0, got " + std::to_string(warmup));
  if (words < 2) throw std::invalid_argument("bench: --words must be at least 2, got " + std::to_string(words));
  if (!(sample > 0.0 && sample <= 1.0))
    throw std::invalid_argument("bench: --sample must be in (0, 1], got " + std::to_string(sample));
}

bool BenchParams::needs(BenchStage stage) const { return std::find(stages.begin(), stages.end(), stage) != stages.end(); }

std::size_t BenchSample::total_bytes() const {
  std::size_t total = 0;
  for (const auto& b : bytes) total += b.size();
  return total;
}

BenchSample load_bench_sample(const core::Dataset& data, const BenchParams& params, Progress& progress) {
  params.validate();
  BenchSample sample;
  sample.root = data.root;
  sample.class_names = data.class_names;
  sample.image.min_side = params.needs(BenchStage::pact) ? std::max(core::kMinImageSide, core::pact_min_image_side(2))
                                                         : core::kMinImageSide;
  // Round-robin candidates: image r of every class, then image r + 1...
  std::vector<std::vector<std::size_t>> by_class(data.class_names.size());
  for (std::size_t i = 0; i < data.images.size(); ++i)
    by_class[static_cast<std::size_t>(data.images[i].label)].push_back(i);
  std::vector<std::size_t> candidates;
  for (std::size_t r = 0; candidates.size() < data.images.size(); ++r)
    for (const auto& members : by_class)
      if (r < members.size()) candidates.push_back(members[r]);
  const std::size_t wanted = params.images == 0 ? candidates.size() : std::min(params.images, candidates.size());

  // Read and check candidates in chunks until enough are usable.
  ProgressTask task(progress, "bench: reading the sample", wanted);
  constexpr std::size_t chunk = 64;
  for (std::size_t first = 0; first < candidates.size() && sample.files.size() < wanted; first += chunk) {
    const std::size_t count = std::min(chunk, candidates.size() - first);
    std::vector<std::vector<unsigned char>> bytes(count);
    std::vector<std::string> problems(count);
    tbb::parallel_for(std::size_t{0}, count, [&](std::size_t k) {
      const fs::path& file = data.images[candidates[first + k]].path;
      try {
        bytes[k] = core::read_file_bytes(file, "an image");
        (void)core::prepare_image(core::decode_gray(bytes[k], file), sample.image, file);
      } catch (const InputError& e) {
        problems[k] = e.what();
      }
      progress.advance(0);
    });
    for (std::size_t k = 0; k < count && sample.files.size() < wanted; ++k) {
      if (!problems[k].empty()) {
        sample.skipped.push_back(problems[k]);
        continue;
      }
      const core::LabeledImage& image = data.images[candidates[first + k]];
      sample.files.push_back(image.path);
      sample.labels.push_back(image.label);
      sample.bytes.push_back(std::move(bytes[k]));
      task.advance();
    }
  }
  if (sample.files.empty()) throw InputError(data.root, "no usable image in the dataset");
  // The stages describe images as a model trained on the sample would: at its median size.
  sample.image.resolution = core::median_resolution(sample.files);

  std::vector<std::size_t> seen(data.class_names.size(), 0);
  for (std::size_t i = 0; i < sample.files.size(); ++i) {
    auto& s = seen[static_cast<std::size_t>(sample.labels[i])];
    (s % 2 == 0 ? sample.train : sample.test).push_back(i);
    ++s;
  }
  if (params.needs(BenchStage::train) || params.needs(BenchStage::predict)) {
    for (std::size_t c = 0; c < seen.size(); ++c) {
      if (seen[c] < 2) {
        throw std::invalid_argument("bench: class '" + data.class_names[c] + "' has " + std::to_string(seen[c]) +
                                    " usable image(s) in the sample; the train and predict stages need at least 2 "
                                    "per class (use --images " + std::to_string(2 * seen.size()) +
                                    " or more, or leave those stages out with --stages)");
      }
    }
  }
  return sample;
}

BenchResult run_bench(const BenchSample& sample, const BenchParams& params, Progress& progress) {
  params.validate();
  BenchResult result;
  const auto prepare_start = Clock::now();
  const Prepared in = prepare(sample, params, result, progress);
  result.prepare_seconds = core::seconds_since(prepare_start);
  result.memory_reset = true;

  for (const BenchStage stage : params.stages) {
    StageResult sr;
    sr.stage = stage;
    const bool whole_set = stage == BenchStage::codebook || stage == BenchStage::train;
    sr.per_image = !whole_set;
    const bool on_test = stage == BenchStage::predict || stage == BenchStage::deploy;
    sr.images = whole_set ? sample.train.size() : on_test ? sample.test.size() : sample.files.size();
    if (stage == BenchStage::describe || stage == BenchStage::encode) sr.patches = result.sample_patches;
    for (const int t : params.threads) sr.runs.push_back(StageRun{t, {}, {}, std::nullopt, std::nullopt});

    const std::size_t runs = static_cast<std::size_t>(params.warmup + params.repeat) * params.threads.size();
    ProgressTask task(progress, "bench " + to_string(stage), runs);
    CancelOnly cancel(progress);
    for (int w = 0; w < params.warmup; ++w) {
      for (const int t : params.threads) {
        const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(t));
        run_stage(stage, sample, params, in, sr, nullptr, cancel);
        task.advance();
      }
    }
    for (int r = 0; r < params.repeat; ++r) {
      for (StageRun& run : sr.runs) {
        const bool reset = core::reset_peak_memory();
        result.memory_reset = result.memory_reset && reset;
        const std::optional<std::size_t> start_bytes = core::current_memory_bytes();
        double seconds = 0.0;
        {
          const tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                          static_cast<std::size_t>(run.threads));
          const auto start = Clock::now();
          const std::optional<double> own = run_stage(stage, sample, params, in, sr, sr.per_image ? &run.latencies : nullptr, cancel);
          seconds = own.value_or(core::seconds_since(start));
        }
        run.seconds.push_back(seconds);
        if (const auto peak = core::peak_memory_bytes()) {
          run.peak_bytes = std::max(run.peak_bytes.value_or(0), *peak);
          if (reset && start_bytes) {
            const std::size_t growth = *peak > *start_bytes ? *peak - *start_bytes : 0;
            run.growth_bytes = std::max(run.growth_bytes.value_or(0), growth);
          }
        }
        task.advance();
      }
    }
    if (stage == BenchStage::codebook) result.codebook_patches = sr.patches;
    std::string summary;
    for (const StageRun& run : sr.runs) {
      std::vector<double> s = run.seconds;
      std::sort(s.begin(), s.end());
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s%d thread%s %.3g s", summary.empty() ? "median " : ", ", run.threads,
                    run.threads == 1 ? "" : "s", s[s.size() / 2]);
      summary += buf;
    }
    task.set_summary(summary);
    result.stages.push_back(std::move(sr));
  }
  return result;
}

}  // namespace centrist::pipeline
