// The linear-time HIK classifier (classifiers/hik_linear_svm.hpp) against
// the exact HIK SVM (classifiers/hik_svm.hpp) on 15-scene bag-of-words
// features, in two modes:
//
//   bench_hik_linear --cv     [--data DIR] [--split S] [--cache PREFIX] [--maps LIST] [--losses LIST]
//                             [--tolerances LIST]
//   bench_hik_linear --cv-mirror [--Cs LIST] [--maps LIST] [--losses LIST] [--tolerances LIST] (and the data flags above)
//   bench_hik_linear --timing [--data DIR] [--split S] [--cache PREFIX] [--sizes LIST] [--max-exact N] [--reps R]
//                             [--map MAP] [--C C] [--losses LOSS] [--tolerances TOLERANCE]
//
// Features: the split S of `centrist experiment` (seed derive_seed(0, S),
// 100 training images per class), a codebook on its training images with
// TrainParams' defaults (HIK k-means, K = 200, the experiment's seeds),
// level-2 pyramids of the training images, of their mirror images and of
// the test images. --cache PREFIX keeps them in PREFIX.{train,mirror,test}.cfeat
// (feature_file.hpp) and reads them back on the next run.
//
// --cv (choosing the defaults; training images only): 5-fold
// cross-validation of the default C grid (cross_validation.hpp, folds from
// derive_seed(split seed, 3) as `--C auto`) on the 1500 training images for
// each map in --maps (homogeneous:ORDER:WINDOW[:PERIOD] or piecewise:BINS)
// and loss in --losses (hinge, squared-hinge) and solver tolerance in
// --tolerances (defaults: HikLinearSvmParams'), and for the exact HIK SVM;
// prints the accuracy of every (map, C) and the time of each grid.
// --cv-mirror: the same folds, but each fold's machine trains as `train`
// does, on its training images and their mirror images (the held-out
// originals are predicted), for the C values of --Cs (default 2, 4, 8, 16).
// --timing: training and prediction of the exact HIK SVM and of hik-linear
// (default parameters, or the map --map) at the sizes of --sizes: 1500 (the training images),
// 3000 (with their mirror images, as `train` does) and above that the
// mirrored set stacked with jittered copies (every non-zero times a factor
// uniform in [0.8, 1.2], seed 7) — labelled as such. Training time is the
// fastest of R runs, exact and linear alternating; prediction is the
// 2985 test images scored with all threads; the test accuracy is printed for
// information (no default is chosen from it). The exact SVM runs up to
// --max-exact samples (default 12000: beyond, its Gram matrix exceeds the
// 1 GiB cache and rows are recomputed on demand).
// Prints Markdown tables with the CPU; exits 1 on bad arguments.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <tbb/info.h>

#include "benchmarks/tools/comparison.hpp"
#include "classifiers/cross_validation.hpp"
#include "classifiers/hik_linear_svm.hpp"
#include "classifiers/hik_svm.hpp"
#include "classifiers/metrics.hpp"
#include "classifiers/pipeline/bow_features.hpp"
#include "classifiers/pipeline/loaded_images.hpp"
#include "classifiers/pipeline/train_params.hpp"
#include "codebook/feature_file.hpp"
#include "core/clock.hpp"
#include "core/dataset.hpp"
#include "core/random.hpp"

namespace {

using namespace centrist;
using namespace centrist::pipeline;
using classifiers::RowMatrixXf;

struct Options {
  bool cv = false, cv_mirror = false, timing = false;
  std::vector<double> Cs = {2, 4, 8, 16};  // --cv-mirror's grid
  std::string data, cache;
  int split = 0;
  std::vector<std::string> maps = {"homogeneous:1:rectangular", "homogeneous:2:rectangular", "homogeneous:3:rectangular",
                                   "homogeneous:2:uniform",     "piecewise:8",               "piecewise:16",
                                   "piecewise:32"};
  // Empty: HikLinearSvmParams' defaults.
  std::vector<std::string> losses;
  std::vector<double> tolerances;
  std::vector<std::size_t> sizes = {1500, 3000, 6000, 12000, 24000};
  std::size_t max_exact = 12000;
  std::string timing_map;  // empty: HikLinearSvmParams' default map
  double timing_C = 0;     // 0: HikLinearSvmParams' default C
  int reps = 3;
};

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--cv") o.cv = true;
    else if (a == "--cv-mirror") o.cv_mirror = true;
    else if (a == "--Cs") {
      o.Cs.clear();
      for (const std::string& c : split_list(value())) o.Cs.push_back(std::stod(c));
    }
    else if (a == "--timing") o.timing = true;
    else if (a == "--data") o.data = value();
    else if (a == "--cache") o.cache = value();
    else if (a == "--split") o.split = std::stoi(value());
    else if (a == "--maps") o.maps = split_list(value());
    else if (a == "--losses") o.losses = split_list(value());
    else if (a == "--tolerances") {
      o.tolerances.clear();
      for (const std::string& t : split_list(value())) o.tolerances.push_back(std::stod(t));
    }
    else if (a == "--map") o.timing_map = value();
    else if (a == "--C") o.timing_C = std::stod(value());
    else if (a == "--max-exact") o.max_exact = std::stoul(value());
    else if (a == "--reps") o.reps = std::max(1, std::stoi(value()));
    else if (a == "--sizes") {
      o.sizes.clear();
      for (const std::string& s : split_list(value())) o.sizes.push_back(std::stoul(s));
    } else throw std::invalid_argument("unknown argument " + a);
  }
  if (!o.cv && !o.cv_mirror && !o.timing) throw std::invalid_argument("give --cv, --cv-mirror or --timing");
  return o;
}

classifiers::HikMapParams parse_map(const std::string& text) {
  const std::vector<std::string> f = [&] {
    std::vector<std::string> v;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ':');) v.push_back(item);
    return v;
  }();
  classifiers::HikMapParams p;
  p.kind = classifiers::hik_map_kind_from_string(f.at(0));
  if (p.kind == classifiers::HikMapKind::piecewise) {
    p.bins = std::stoi(f.at(1));
  } else {
    p.order = std::stoi(f.at(1));
    if (f.size() > 2) p.window = classifiers::hik_map_window_from_string(f[2]);
    if (f.size() > 3) p.period = std::stod(f[3]);
  }
  p.validate();
  return p;
}

std::string cpu_name() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown CPU";
}

struct Features {
  codebook::FeatureTable train, mirror, test;
};

// The split's features, from the cache when it has them.
Features split_features(const Options& o) {
  Features f;
  const auto file = [&](const char* part) { return std::filesystem::path(o.cache + "." + part + ".cfeat"); };
  if (!o.cache.empty() && std::filesystem::exists(file("test"))) {
    f.train = codebook::read_features(file("train"));
    f.mirror = codebook::read_features(file("mirror"));
    f.test = codebook::read_features(file("test"));
    return f;
  }
  const auto root = o.data.empty() ? bench::scene15_dir() : std::optional<std::filesystem::path>(o.data);
  if (!root) throw std::runtime_error("15-scene not found: give --data DIR or set CENTRIST_SCENE15");
  const core::Dataset data = core::scan_dataset(*root);
  const std::uint64_t seed = core::derive_seed(0, static_cast<std::uint64_t>(o.split));
  const core::Split split = core::random_split(data, 100, seed);
  TrainParams params;
  const LoadedImages images = load_images(data, load_options_for(params), params.codebook.sample.dense);
  codebook::CodebookTrainingParams cp = params.codebook;
  cp.sample.dense = images.dense;
  cp.sample.seed = core::derive_seed(seed, 1);
  cp.kmeans.seed = core::derive_seed(seed, 2);
  const std::vector<std::size_t> train = images.usable_only(split.train), test = images.usable_only(split.test);
  const codebook::BowEncoder encoder(train_codebook_on(images, train, cp), params.bow, params.assign);
  const auto table = [&](RowMatrixXf X, const std::vector<std::size_t>& rows) {
    codebook::FeatureTable t;
    t.class_names = data.class_names;
    for (std::size_t i : rows) {
      t.labels.push_back(data.images[i].label);
      t.paths.push_back(data.images[i].path.string());
    }
    t.features = std::move(X);
    return t;
  };
  f.train = table(bow_features(encoder, images, train), train);
  f.mirror = table(mirrored_bow_features(encoder, images, train), train);
  f.test = table(bow_features(encoder, images, test), test);
  if (!o.cache.empty()) {
    codebook::write_features(file("train"), f.train, codebook::FeatureFormat::binary);
    codebook::write_features(file("mirror"), f.mirror, codebook::FeatureFormat::binary);
    codebook::write_features(file("test"), f.test, codebook::FeatureFormat::binary);
  }
  return f;
}

std::vector<double> tolerances_or_default(const Options& o) {
  return o.tolerances.empty() ? std::vector<double>{classifiers::HikLinearSvmParams{}.tolerance} : o.tolerances;
}

std::vector<std::string> losses_or_default(const Options& o) {
  return o.losses.empty() ? std::vector<std::string>{to_string(classifiers::HikLinearSvmParams{}.loss)} : o.losses;
}

using core::seconds_since;

void print_cv_row(const std::string& name, const classifiers::CvResult& r, double seconds, bool header) {
  if (header) {
    std::printf("| classifier |");
    for (const auto& p : r.points) std::printf(" C=%g |", p.C);
    std::printf(" best | grid time |\n|---|");
    for (std::size_t i = 0; i <= r.points.size(); ++i) std::printf("---:|");
    std::printf("---:|\n");
  }
  std::printf("| %s |", name.c_str());
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    std::printf(i == r.best ? " **%.2f** |" : " %.2f |", 100.0 * r.points[i].mean_per_class_accuracy);
  }
  std::printf(" C=%g %.2f | %.1f s |\n", r.best_point().C, 100.0 * r.best_point().mean_per_class_accuracy, seconds);
  std::fflush(stdout);
}

void run_cv(const Options& o, const Features& f) {
  const int classes = static_cast<int>(f.train.class_names.size());
  classifiers::CvParams cv;
  cv.seed = core::derive_seed(core::derive_seed(0, static_cast<std::uint64_t>(o.split)), 3);
  std::printf("\n5-fold cross-validation on the %zu training images of split %d (mean per-class accuracy, %%):\n\n",
              f.train.rows(), o.split);
  auto t = std::chrono::steady_clock::now();
  const classifiers::CvResult exact =
      classifiers::cross_validate(classifiers::HikSvmParams{}, f.train.features, f.train.labels, classes, cv);
  print_cv_row("exact HIK SVM", exact, seconds_since(t), true);
  for (const double tolerance : tolerances_or_default(o)) {
    for (const std::string& loss : losses_or_default(o)) {
      for (const std::string& m : o.maps) {
        classifiers::HikLinearSvmParams p;
        p.map = parse_map(m);
        p.loss = classifiers::linear_loss_from_string(loss);
        p.tolerance = tolerance;
        t = std::chrono::steady_clock::now();
        const classifiers::CvResult r = classifiers::cross_validate(p, f.train.features, f.train.labels, classes, cv);
        char name[160];
        std::snprintf(name, sizeof name, "hik-linear %s %s tol %g", m.c_str(), loss.c_str(), tolerance);
        print_cv_row(name, r, seconds_since(t), false);
      }
    }
  }
}

// --cv-mirror: 5-fold cross-validation as training does it, each fold's
// machine trained on its training images and their mirror images and
// tested on the held-out originals (pooled mean per-class accuracy).
double mirrored_cv_accuracy(const classifiers::ClassifierParams& p, const Features& f, const std::vector<int>& fold_of,
                            int folds, double& seconds) {
  const int classes = static_cast<int>(f.train.class_names.size());
  std::vector<int> predicted(f.train.labels.size(), -1);
  seconds = 0.0;
  for (int k = 0; k < folds; ++k) {
    std::vector<Eigen::Index> train, held;
    for (std::size_t i = 0; i < fold_of.size(); ++i) (fold_of[i] == k ? held : train).push_back(static_cast<Eigen::Index>(i));
    RowMatrixXf X(static_cast<Eigen::Index>(2 * train.size()), f.train.features.cols());
    RowMatrixXf H(static_cast<Eigen::Index>(held.size()), f.train.features.cols());
    std::vector<int> labels;
    for (std::size_t r = 0; r < train.size(); ++r) {
      X.row(static_cast<Eigen::Index>(r)) = f.train.features.row(train[r]);
      X.row(static_cast<Eigen::Index>(train.size() + r)) = f.mirror.features.row(train[r]);
    }
    for (int copy = 0; copy < 2; ++copy)
      for (Eigen::Index i : train) labels.push_back(f.train.labels[static_cast<std::size_t>(i)]);
    for (std::size_t r = 0; r < held.size(); ++r) H.row(static_cast<Eigen::Index>(r)) = f.train.features.row(held[r]);
    const auto t = std::chrono::steady_clock::now();
    const classifiers::AnyClassifier c = classifiers::AnyClassifier::train(p, X, labels, classes);
    seconds += seconds_since(t);
    const std::vector<int> out = c.get().predict_all(H);
    for (std::size_t r = 0; r < held.size(); ++r) predicted[static_cast<std::size_t>(held[r])] = out[r];
  }
  return 100.0 * classifiers::ConfusionMatrix(f.train.labels, predicted, classes).mean_per_class_accuracy();
}

void run_cv_mirror(const Options& o, const Features& f) {
  const int classes = static_cast<int>(f.train.class_names.size());
  const std::vector<int> fold_of = classifiers::stratified_folds(
      f.train.labels, classes, 5, core::derive_seed(core::derive_seed(0, static_cast<std::uint64_t>(o.split)), 3));
  std::printf("\n5-fold cross-validation with mirror training on the %zu training images of split %d (each fold trains on "
              "its images and their mirror images; mean per-class accuracy of the held-out originals, %%; training "
              "seconds summed over the folds):\n\n| classifier |",
              f.train.rows(), o.split);
  for (double C : o.Cs) std::printf(" C=%g |", C);
  std::printf(" training time at C=8 |\n|---|");
  for (std::size_t i = 0; i <= o.Cs.size(); ++i) std::printf("---:|");
  std::printf("\n");
  const auto row = [&](const std::string& name, classifiers::ClassifierParams p) {
    std::printf("| %s |", name.c_str());
    double at8 = 0.0;
    for (double C : o.Cs) {
      std::visit([C](auto& q) { if constexpr (requires { q.C; }) q.C = C; }, p);
      double seconds = 0.0;
      std::printf(" %.2f |", mirrored_cv_accuracy(p, f, fold_of, 5, seconds));
      std::fflush(stdout);
      if (C == 8) at8 = seconds;
    }
    std::printf(" %.2f s |\n", at8);
    std::fflush(stdout);
  };
  row("exact HIK SVM", classifiers::HikSvmParams{});
  for (const double tolerance : tolerances_or_default(o)) {
    for (const std::string& loss : losses_or_default(o)) {
      for (const std::string& m : o.maps) {
        classifiers::HikLinearSvmParams p;
        p.map = parse_map(m);
        p.tolerance = tolerance;
        p.loss = classifiers::linear_loss_from_string(loss);
        char name[160];
        std::snprintf(name, sizeof name, "hik-linear %s %s tol %g", m.c_str(), loss.c_str(), tolerance);
        row(name, p);
      }
    }
  }
}

// The first n rows of: the training images, their mirror images, then
// jittered copies of both (copy k: seed derive_seed(7, k)).
RowMatrixXf training_set(const Features& f, std::size_t n, std::vector<int>& labels) {
  const auto base = static_cast<std::size_t>(f.train.features.rows());
  RowMatrixXf X(static_cast<Eigen::Index>(n), f.train.features.cols());
  labels.clear();
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t copy = r / (2 * base), within = r % (2 * base);
    const bool mirrored = within >= base;
    const auto src = static_cast<Eigen::Index>(mirrored ? within - base : within);
    X.row(static_cast<Eigen::Index>(r)) = (mirrored ? f.mirror : f.train).features.row(src);
    labels.push_back(f.train.labels[static_cast<std::size_t>(src)]);
    if (copy == 0) continue;
    core::Rng rng(core::derive_seed(core::derive_seed(7, copy), r));
    for (Eigen::Index j = 0; j < X.cols(); ++j) {
      float& v = X(static_cast<Eigen::Index>(r), j);
      if (v != 0.0f) v *= static_cast<float>(0.8 + 0.4 * rng.uniform());
    }
  }
  return X;
}

std::string describe_size(std::size_t n, std::size_t base) {
  if (n <= base) return std::to_string(n) + " (training images)";
  if (n <= 2 * base) return std::to_string(n) + " (+ mirror images)";
  return std::to_string(n) + " (+ jittered copies)";
}

// Wall and CPU (all threads) seconds of the fastest of the runs.
struct Timing {
  double wall = 1e300, cpu = 1e300;
  template <class F>
  void measure(F&& f) {
    const auto t = std::chrono::steady_clock::now();
    const std::clock_t c = std::clock();
    f();
    wall = std::min(wall, seconds_since(t));
    cpu = std::min(cpu, static_cast<double>(std::clock() - c) / CLOCKS_PER_SEC);
  }
};

void run_timing(const Options& o, const Features& f) {
  const int classes = static_cast<int>(f.train.class_names.size());
  const auto base = static_cast<std::size_t>(f.train.features.rows());
  classifiers::HikLinearSvmParams lp;
  if (!o.timing_map.empty()) lp.map = parse_map(o.timing_map);
  if (!o.tolerances.empty()) lp.tolerance = o.tolerances.front();
  if (!o.losses.empty()) lp.loss = classifiers::linear_loss_from_string(o.losses.front());
  if (o.timing_C > 0) lp.C = o.timing_C;
  std::printf("\nTraining (wall and CPU seconds, fastest of %d) and prediction with %d threads; hik-linear map %s:%d:%s, "
              "C = %g, %s loss, tolerance %g; %zu test images (accuracy for information only):\n\n",
              o.reps, tbb::info::default_concurrency(), to_string(lp.map.kind).c_str(),
              lp.map.kind == classifiers::HikMapKind::piecewise ? lp.map.bins : lp.map.order,
              to_string(lp.map.window).c_str(), lp.C, to_string(lp.loss).c_str(), lp.tolerance, f.test.rows());
  std::printf("| n | exact train | hik-linear train | exact / linear (wall, CPU) | exact predict per image | "
              "hik-linear predict per image | exact acc %% | hik-linear acc %% | hik-linear epochs (max) |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (std::size_t n : o.sizes) {
    std::vector<int> labels;
    const RowMatrixXf X = training_set(f, n, labels);
    const bool run_exact = n <= o.max_exact;
    Timing exact_t, linear_t;
    classifiers::HikSvm exact;
    classifiers::HikLinearSvm linear(lp);
    for (int r = 0; r < o.reps; ++r) {
      if (run_exact) exact_t.measure([&] { exact = classifiers::train_hik_svm(X, labels, classes); });
      linear_t.measure([&] {
        linear = classifiers::HikLinearSvm(lp);
        linear.train(X, labels, classes);
      });
    }
    const auto predict = [&](const classifiers::Classifier& c, double& seconds) {
      std::vector<int> p;
      seconds = bench::min_seconds([&] { p = c.predict_all(f.test.features); }, o.reps) / static_cast<double>(f.test.rows());
      return 100.0 * classifiers::ConfusionMatrix(f.test.labels, p, classes).mean_per_class_accuracy();
    };
    const auto both = [](const Timing& t) {
      return bench::format_seconds(t.wall) + " (CPU " + bench::format_seconds(t.cpu) + ")";
    };
    double exact_p = 0, linear_p = 0;
    const double exact_acc = run_exact ? predict(exact, exact_p) : 0.0;
    const double linear_acc = predict(linear, linear_p);
    const int epochs = *std::max_element(linear.epochs().begin(), linear.epochs().end());
    if (run_exact) {
      std::printf("| %s | %s | %s | %.1fx, %.1fx | %s | %s | %.2f | %.2f | %d |\n", describe_size(n, base).c_str(),
                  both(exact_t).c_str(), both(linear_t).c_str(), exact_t.wall / linear_t.wall, exact_t.cpu / linear_t.cpu,
                  bench::format_seconds(exact_p).c_str(), bench::format_seconds(linear_p).c_str(), exact_acc, linear_acc,
                  epochs);
    } else {
      std::printf("| %s | – | %s | – | – | %s | – | %.2f | %d |\n", describe_size(n, base).c_str(),
                  both(linear_t).c_str(), bench::format_seconds(linear_p).c_str(), linear_acc, epochs);
    }
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    std::printf("CPU: %s (%s); built for %s; the exact SVM's HIK kernels and hik-linear's lane loops run their %s "
                "version (run-time dispatch)\n",
                cpu_name().c_str(), __builtin_cpu_supports("avx512f") ? "AVX-512" : __builtin_cpu_supports("avx2") ? "AVX2" : "no AVX2",
#if defined(__AVX512F__)
                "AVX-512 (-march=native)",
#elif defined(__AVX2__)
                "AVX2 (-march=native)",
#else
                "x86-64-v2",
#endif
                __builtin_cpu_supports("avx512f") ? "AVX-512" : __builtin_cpu_supports("avx2") ? "AVX2" : "x86-64-v2");
    const Features f = split_features(o);
    std::printf("features: %zu training, %zu mirror, %zu test images, %zu dimensions\n", f.train.rows(), f.mirror.rows(),
                f.test.rows(), f.train.dims());
    if (o.cv) run_cv(o, f);
    if (o.cv_mirror) run_cv_mirror(o, f);
    if (o.timing) run_timing(o, f);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_hik_linear: %s\n", e.what());
    return 1;
  }
  return 0;
}
