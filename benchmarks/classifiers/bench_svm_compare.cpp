// Side-by-side comparison of the HIK SVM of the bag-of-words pipeline:
// ours (classifiers/hik_svm.hpp) against LIBSVM with a
// precomputed kernel and OpenCV's cv::ml::SVM with the INTER kernel, on the
// same data, in the same run.
//
//   bench_svm_compare [--features FILE] [--train-per-class N] [--C C] [--reps R]
//                     [--opencv-reps R] [--json FILE]
//
// Data: by default honest synthetic bag-of-words pyramids with the real
// shape (tests/support/synthetic_data.hpp: 15 classes, 100 training and 100
// test images per class, 200 words x 31 pyramid blocks = 6200 dimensions,
// integer counts, ~680 non-zeros per vector, seed 1). With --features, a
// feature file written by `centrist encode` (codebook/feature_file.hpp; any
// of its formats): the first N images of each class (file order) train,
// the rest test.
//
// Measured (each the fastest of R runs, ours and the peers alternating):
//  - HIK kernel matrix of the training set: ours (sparse-aware,
//    kernels/sparse_kernels.hpp, all cores and 1 thread) against the
//    LIBSVM user's computation of the precomputed kernel, one thread, in two
//    ways: a dense vectorised loop over the float rows (our dense
//    kernels::gram_matrix code, the fastest generic loop we have: the
//    strongest peer, used for the totals) and LIBSVM's sparse svm_node rows
//    merged pairwise (the loop of LIBSVM's Kernel::dot with min instead of
//    the product, as libHIK added HIK to LIBSVM); both include filling
//    LIBSVM's precomputed rows;
//  - training: kernel matrix + all binary SVMs (ours: 15 one-vs-rest SMO
//    problems solved in parallel + the fast prediction tables; LIBSVM: its
//    one-vs-one C-SVC on the precomputed kernel; OpenCV: SVM::train with
//    INTER, one-vs-one, kernel computed inside), and the SVM solves alone;
//  - prediction per image, one image at a time: ours exact and table
//    (independent of the number of support vectors), LIBSVM (kernel values
//    against its support vectors with the dense vectorised loop, then
//    svm_predict), OpenCV SVM::predict;
//  - mean per-class accuracy (SPEC 5) of every model on the test images;
//  - the lookup-table approximation's error on real-valued features (the
//    same vectors L1-normalised per pyramid level with the SPM level
//    weights 1/4, 1/4, 1/2, so that the integer-knot path does not apply):
//    largest and mean |table - exact| decision value against the documented
//    bound (kernels/hik_table.hpp), for 8 to 64 knots, and how many test
//    predictions change.
// Same C for all (default 1, LIBSVM's default) and the same stopping
// tolerance 1e-3 (LIBSVM's -e; OpenCV's TermCriteria EPS). Prints Markdown
// tables; --json writes the ratio rows (benchmarks/README.md convention).
// Exits 1 when our fast exact decisions disagree with the naive sum or a
// table error exceeds its bound.
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <tbb/global_control.h>
#include <tbb/info.h>

#include "classifiers/hik_svm.hpp"
#include "classifiers/metrics.hpp"
#include "codebook/feature_file.hpp"
#include "kernels/hik_table.hpp"
#include "kernels/kernel_matrix.hpp"
#include "kernels/sparse_kernels.hpp"
#include "benchmarks/tools/comparison.hpp"
#include "support/synthetic_data.hpp"

#if CENTRIST_HAVE_LIBSVM
#if __has_include(<libsvm/svm.h>)
#include <libsvm/svm.h>
#else
#include <svm.h>
#endif
#endif
#if CENTRIST_HAVE_OPENCV_ML
#include <opencv2/ml.hpp>
#endif

namespace {

using namespace centrist;
using classifiers::ConfusionMatrix;
using classifiers::HikSvm;
using classifiers::HikSvmParams;
using testing::SyntheticData;
using kernels::RowMatrixXf;

struct Options {
  std::optional<std::string> features;
  int train_per_class = 100;
  double C = 1.0;
  int reps = 3;
  int opencv_reps = 1;
};

Options parse(const std::vector<std::string>& rest) {
  Options o;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    const auto value = [&](const char* name) {
      if (i + 1 >= rest.size()) throw std::invalid_argument(std::string(name) + " needs a value");
      return rest[++i];
    };
    if (rest[i] == "--features") o.features = value("--features");
    else if (rest[i] == "--train-per-class") o.train_per_class = std::stoi(value("--train-per-class"));
    else if (rest[i] == "--C") o.C = std::stod(value("--C"));
    else if (rest[i] == "--reps") o.reps = std::max(1, std::stoi(value("--reps")));
    else if (rest[i] == "--opencv-reps") o.opencv_reps = std::max(1, std::stoi(value("--opencv-reps")));
    else throw std::invalid_argument("unknown argument '" + rest[i] + "'");
  }
  return o;
}

struct Dataset {
  std::string description;
  int num_classes = 0;
  SyntheticData train, test;
};

Dataset load_data(const Options& o) {
  Dataset d;
  if (!o.features) {
    testing::SyntheticBowParams p;
    p.per_class = o.train_per_class + 100;
    testing::split_per_class(testing::synthetic_bow(p), p.num_classes, o.train_per_class, d.train, d.test);
    d.num_classes = p.num_classes;
    d.description = "synthetic bag-of-words pyramids (200 words x 31 blocks, integer counts, seed 1)";
    return d;
  }
  const codebook::FeatureTable t = codebook::read_features(*o.features);
  SyntheticData all;
  std::vector<Eigen::Index> keep;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (t.labels[i] >= 0) keep.push_back(static_cast<Eigen::Index>(i));
  }
  all.X.resize(static_cast<Eigen::Index>(keep.size()), t.features.cols());
  for (std::size_t k = 0; k < keep.size(); ++k) {
    all.X.row(static_cast<Eigen::Index>(k)) = t.features.row(keep[k]);
    all.labels.push_back(t.labels[static_cast<std::size_t>(keep[k])]);
  }
  d.num_classes = static_cast<int>(t.class_names.size());
  testing::split_per_class(all, d.num_classes, o.train_per_class, d.train, d.test);
  d.description = "features of " + *o.features;
  return d;
}

// Per pyramid level (31 blocks of K words: 1, 5, 25 blocks), L1 norm times
// the SPM level weight; for other dimensions, the whole vector's L1 norm.
RowMatrixXf level_normalised(const RowMatrixXf& X) {
  RowMatrixXf Y = X;
  const bool pyramid = X.cols() % 31 == 0;
  const Eigen::Index K = pyramid ? X.cols() / 31 : X.cols();
  const Eigen::Index first[3] = {0, 1, 6};
  const Eigen::Index count[3] = {1, 5, 25};
  const float weight[3] = {0.25f, 0.25f, 0.5f};
  for (Eigen::Index i = 0; i < Y.rows(); ++i) {
    if (!pyramid) {
      const float s = Y.row(i).sum();
      if (s > 0) Y.row(i) /= s;
      continue;
    }
    for (int l = 0; l < 3; ++l) {
      auto seg = Y.row(i).segment(first[l] * K, count[l] * K);
      const float s = seg.sum();
      if (s > 0) seg *= weight[l] / s;
    }
  }
  return Y;
}

double accuracy(const std::vector<int>& truth, const std::vector<int>& predicted, int classes) {
  return ConfusionMatrix(truth, predicted, classes).mean_per_class_accuracy();
}

struct ModelRow {
  std::string name;
  double train_s = 0;
  double predict_s = 0;  // per image
  double accuracy = 0;
};

std::string pct(double a) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << 100.0 * a << " %";
  return s.str();
}

#if CENTRIST_HAVE_LIBSVM
void quiet(const char*) {}

// A sparse LIBSVM row of a dense vector (1-based indices, terminator -1).
std::vector<svm_node> sparse_nodes(const float* x, Eigen::Index d) {
  std::vector<svm_node> r;
  for (Eigen::Index j = 0; j < d; ++j) {
    if (x[j] != 0.0f) r.push_back({static_cast<int>(j) + 1, x[j]});
  }
  r.push_back({-1, 0.0});
  return r;
}

// HIK of two sparse LIBSVM rows: LIBSVM's Kernel::dot merge loop with min.
double hik_nodes(const svm_node* a, const svm_node* b) {
  double s = 0;
  while (a->index != -1 && b->index != -1) {
    if (a->index == b->index) {
      s += std::min(a->value, b->value);
      ++a;
      ++b;
    } else if (a->index > b->index) {
      ++b;
    } else {
      ++a;
    }
  }
  return s;
}

struct LibsvmPeer {
  std::vector<std::vector<svm_node>> sparse;   // training rows, LIBSVM's input format
  std::vector<std::vector<svm_node>> kernel;   // precomputed rows: serial, K(i, 0..n)
  std::vector<svm_node*> x;
  std::vector<double> y;
  svm_problem problem{};
  svm_parameter param{};
  svm_model* model = nullptr;

  LibsvmPeer(const SyntheticData& train, double C) {
    for (Eigen::Index i = 0; i < train.X.rows(); ++i) sparse.push_back(sparse_nodes(train.X.row(i).data(), train.X.cols()));
    y.assign(train.labels.begin(), train.labels.end());
    param.svm_type = C_SVC;
    param.kernel_type = PRECOMPUTED;
    param.C = C;
    param.eps = 1e-3;
    param.cache_size = 100;
    param.shrinking = 1;
  }
  ~LibsvmPeer() {
    if (model != nullptr) svm_free_and_destroy_model(&model);
  }
  // The precomputed rows from a kernel matrix K (n x n).
  void set_kernel(const RowMatrixXf& K) {
    const auto n = static_cast<std::size_t>(K.rows());
    kernel.assign(n, std::vector<svm_node>(n + 2));
    for (std::size_t i = 0; i < n; ++i) {
      kernel[i][0] = {0, static_cast<double>(i + 1)};
      for (std::size_t j = 0; j < n; ++j) {
        kernel[i][j + 1] = {static_cast<int>(j) + 1, K(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j))};
      }
      kernel[i][n + 1] = {-1, 0.0};
    }
    finish();
  }
  // The precomputed rows by LIBSVM's sparse merge, one pair at a time.
  void merge_kernel() {
    const std::size_t n = sparse.size();
    kernel.assign(n, std::vector<svm_node>(n + 2));
    for (std::size_t i = 0; i < n; ++i) {
      kernel[i][0] = {0, static_cast<double>(i + 1)};
      kernel[i][n + 1] = {-1, 0.0};
      for (std::size_t j = i; j < n; ++j) {
        const double k = hik_nodes(sparse[i].data(), sparse[j].data());
        kernel[i][j + 1] = {static_cast<int>(j) + 1, k};
        kernel[j][i + 1] = {static_cast<int>(i) + 1, k};
      }
    }
    finish();
  }
  void finish() {
    x.clear();
    for (auto& r : kernel) x.push_back(r.data());
    problem.l = static_cast<int>(kernel.size());
    problem.y = y.data();
    problem.x = x.data();
  }
  void train() {
    if (model != nullptr) svm_free_and_destroy_model(&model);
    model = svm_train(&problem, &param);
  }
  // Kernel values against the support vectors only (what svm_predict reads
  // of a precomputed row: 1-based serial numbers), by the dense vectorised
  // loop, then the prediction.
  int predict(const float* q, const RowMatrixXf& train, const std::vector<int>& sv, std::vector<svm_node>& row) const {
    const auto n = static_cast<std::size_t>(train.rows());
    row.resize(n + 2);
    row[0] = {0, 0.0};
    row[n + 1] = {-1, 0.0};
    for (int s : sv) {
      row[static_cast<std::size_t>(s)] = {s, kernels::hik(q, train.row(s - 1).data(), static_cast<std::size_t>(train.cols()))};
    }
    return static_cast<int>(svm_predict(model, row.data()));
  }
};
#endif

// Everything the sections of the comparison share.
struct Run {
  Options opt;
  Dataset data;
  std::vector<bench::ComparisonRow> rows;
  std::vector<ModelRow> models;
  std::vector<int> pred;  // scratch: predictions of the test set
  int mismatches = 0;     // failed exactness or bound checks
  // Ours, for the peers' rows.
  HikSvm ours;
  double ours_gram = 0, ours_gram_1 = 0, ours_smo = 0, ours_train = 0, ours_train_1 = 0, ours_pred = 0,
         table_pred = 0;
  int threads = 1;
  std::string shape;
  double per_image(double seconds) const { return seconds / static_cast<double>(data.test.X.rows()); }
  void predict_all_serially(const HikSvm& svm) {
    const RowMatrixXf& Xt = data.test.X;
    for (Eigen::Index i = 0; i < Xt.rows(); ++i) pred[static_cast<std::size_t>(i)] = svm.predict(Xt.row(i).data());
  }
};

// Fast exact decision values against the naive sums on 50 test images.
int check_exact(const HikSvm& svm, const RowMatrixXf& Xt) {
  int mismatches = 0;
  std::vector<double> fast(svm.tasks().size()), naive(svm.tasks().size());
  for (Eigen::Index i = 0; i < std::min<Eigen::Index>(Xt.rows(), 50); ++i) {
    svm.decisions(Xt.row(i).data(), fast.data());
    svm.naive_decisions(Xt.row(i).data(), naive.data());
    for (std::size_t t = 0; t < fast.size(); ++t)
      if (std::abs(fast[t] - naive[t]) > 1e-5 * (1.0 + std::abs(naive[t]))) ++mismatches;
  }
  return mismatches;
}

// Ours: kernel matrix, SVM solves, training and prediction (exact, table, one-vs-one).
void run_ours(Run& r) {
  const RowMatrixXf& X = r.data.train.X;
  const int C = r.data.num_classes;
  const kernels::SparseRows S = kernels::SparseRows::from_dense(X);
  RowMatrixXf K;
  r.ours_gram = bench::min_seconds([&] { K = kernels::sparse_gram_matrix(kernels::KernelKind::hik, S); }, r.opt.reps);
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    r.ours_gram_1 = bench::min_seconds([&] { K = kernels::sparse_gram_matrix(kernels::KernelKind::hik, S); }, r.opt.reps);
  }
  HikSvmParams hp;
  hp.C = r.opt.C;
  const auto& labels = r.data.train.labels;
  r.ours_smo = bench::min_seconds(
      [&] { classifiers::train_dual(classifiers::KernelSource(K), labels, C, hp.C, hp.solver, hp.multiclass); },
      r.opt.reps);
  r.ours_train = bench::min_seconds([&] { r.ours = classifiers::train_hik_svm(X, labels, C, hp); }, r.opt.reps);
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    r.ours_train_1 = bench::min_seconds([&] { r.ours = classifiers::train_hik_svm(X, labels, C, hp); }, r.opt.reps);
  }
  r.ours_pred = r.per_image(bench::min_seconds([&] { r.predict_all_serially(r.ours); }, r.opt.reps));
  const double ours_acc = accuracy(r.data.test.labels, r.pred, C);
  r.mismatches += check_exact(r.ours, r.data.test.X);
  HikSvm table = r.ours;
  table.set_evaluation(classifiers::HikEvaluation::table, 32);
  r.table_pred = r.per_image(bench::min_seconds([&] { r.predict_all_serially(table); }, r.opt.reps));
  const double table_acc = accuracy(r.data.test.labels, r.pred, C);
  HikSvmParams ovo = hp;
  ovo.multiclass.strategy = classifiers::MulticlassStrategy::one_vs_one;
  HikSvm ours_ovo;
  const double ovo_train = bench::min_seconds([&] { ours_ovo = classifiers::train_hik_svm(X, labels, C, ovo); }, r.opt.reps);
  const double ovo_pred = r.per_image(bench::min_seconds([&] { r.predict_all_serially(ours_ovo); }, r.opt.reps));
  const double ovo_acc = accuracy(r.data.test.labels, r.pred, C);
  r.models.push_back({"ours, one-vs-rest, exact prediction", r.ours_train, r.ours_pred, ours_acc});
  r.models.push_back({"ours, one-vs-rest, table prediction (32 knots)", r.ours_train, r.table_pred, table_acc});
  r.models.push_back({"ours, one-vs-rest, 1 thread", r.ours_train_1, r.ours_pred, ours_acc});
  r.models.push_back({"ours, one-vs-one, exact prediction", ovo_train, ovo_pred, ovo_acc});
}

#if CENTRIST_HAVE_LIBSVM
// LIBSVM with a precomputed kernel (our dense loop and its sparse svm_node merge).
void run_libsvm(Run& r) {
  const RowMatrixXf& X = r.data.train.X;
  const RowMatrixXf& Xt = r.data.test.X;
  svm_set_print_string_function(&quiet);
  LibsvmPeer peer(r.data.train, r.opt.C);
  double kernel_s = 0;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    kernel_s = bench::min_seconds(
        [&] { peer.set_kernel(kernels::gram_matrix({kernels::KernelKind::hik}, X, kernels::GramMethod::dense)); },
        r.opt.reps);
  }
  const double merge_s = bench::min_seconds([&] { peer.merge_kernel(); }, 1);
  const double train_s = bench::min_seconds([&] { peer.train(); }, r.opt.reps);
  std::vector<int> sv(static_cast<std::size_t>(svm_get_nr_sv(peer.model)));
  svm_get_sv_indices(peer.model, sv.data());
  std::vector<svm_node> row;
  double pred_s = 0;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    pred_s = r.per_image(bench::min_seconds(
        [&] {
          for (Eigen::Index i = 0; i < Xt.rows(); ++i) r.pred[static_cast<std::size_t>(i)] = peer.predict(Xt.row(i).data(), X, sv, row);
        },
        r.opt.reps));
  }
  const double acc = accuracy(r.data.test.labels, r.pred, r.data.num_classes);
  const std::string name = "LIBSVM " + std::to_string(LIBSVM_VERSION / 100) + "." + std::to_string(LIBSVM_VERSION % 100);
  r.models.push_back({name + ", precomputed HIK (dense loop), one-vs-one", kernel_s + train_s, pred_s, acc});
  const std::string dense = name + " precomputed kernel, dense vectorised loop, 1 thread";
  r.rows.push_back({"HIK kernel matrix " + r.shape, r.ours_gram, dense, kernel_s});
  r.rows.push_back({"HIK kernel matrix " + r.shape + ", ours on 1 thread", r.ours_gram_1, dense, kernel_s});
  r.rows.push_back({"HIK kernel matrix " + r.shape, r.ours_gram, name + " precomputed kernel, sparse svm_node merge, 1 thread", merge_s});
  r.rows.push_back({"SVM solves on the kernel matrix", r.ours_smo, name + " svm_train (precomputed)", train_s});
  r.rows.push_back({"training: kernel + all SVMs", r.ours_train, name + " kernel (dense loop) + svm_train", kernel_s + train_s});
  r.rows.push_back({"training: kernel + all SVMs, ours on 1 thread", r.ours_train_1, name + " kernel (dense loop) + svm_train",
                    kernel_s + train_s});
  r.rows.push_back({"prediction per image (exact)", r.ours_pred, name + " kernel values + svm_predict", pred_s});
  r.rows.push_back({"prediction per image (table)", r.table_pred, name + " kernel values + svm_predict", pred_s});
  std::cout << "LIBSVM: " << sv.size() << " support vectors (ours: " << r.ours.support_vectors().rows() << ").\n";
}
#endif

#if CENTRIST_HAVE_OPENCV_ML
// cv::ml::SVM with its INTER kernel.
void run_opencv(Run& r) {
  const RowMatrixXf& X = r.data.train.X;
  const RowMatrixXf& Xt = r.data.test.X;
  const auto n = X.rows();
  const cv::Mat samples(static_cast<int>(n), static_cast<int>(X.cols()), CV_32F, const_cast<float*>(X.data()));
  cv::Mat responses(static_cast<int>(n), 1, CV_32S);
  for (Eigen::Index i = 0; i < n; ++i) responses.at<int>(static_cast<int>(i)) = r.data.train.labels[static_cast<std::size_t>(i)];
  const cv::Ptr<cv::ml::TrainData> td = cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, responses);
  cv::Ptr<cv::ml::SVM> svm;
  const double train_s = bench::min_seconds(
      [&] {
        svm = cv::ml::SVM::create();
        svm->setType(cv::ml::SVM::C_SVC);
        svm->setKernel(cv::ml::SVM::INTER);
        svm->setC(r.opt.C);
        svm->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 10'000'000, 1e-3));
        svm->train(td);
      },
      r.opt.opencv_reps);
  const double pred_s = r.per_image(bench::min_seconds(
      [&] {
        for (Eigen::Index i = 0; i < Xt.rows(); ++i) {
          const cv::Mat q(1, static_cast<int>(Xt.cols()), CV_32F, const_cast<float*>(Xt.row(i).data()));
          r.pred[static_cast<std::size_t>(i)] = static_cast<int>(svm->predict(q));
        }
      },
      1));
  const double acc = accuracy(r.data.test.labels, r.pred, r.data.num_classes);
  r.models.push_back({"cv::ml::SVM " CV_VERSION ", INTER, one-vs-one", train_s, pred_s, acc});
  const std::string name = "cv::ml::SVM " CV_VERSION " INTER";
  r.rows.push_back({"training: kernel + all SVMs", r.ours_train, name + " train", train_s});
  r.rows.push_back({"training: kernel + all SVMs, ours on 1 thread", r.ours_train_1, name + " train", train_s});
  r.rows.push_back({"prediction per image (exact)", r.ours_pred, name + " predict", pred_s});
  std::cout << "OpenCV: " << svm->getSupportVectors().rows << " support vectors.\n";
}
#endif

// The lookup-table approximation on real-valued features: errors against
// the exact decision values, their bound (which must hold), speed.
void table_approximation(Run& r) {
  const RowMatrixXf Xn = level_normalised(r.data.train.X);
  const RowMatrixXf Xtn = level_normalised(r.data.test.X);
  HikSvmParams np;
  np.C = 10.0 * r.opt.C;  // normalised kernel values are ~1: a comparable margin regime
  const HikSvm exact = classifiers::train_hik_svm(Xn, r.data.train.labels, r.data.num_classes, np);
  const std::vector<int> exact_pred = exact.predict_all(Xtn);
  std::cout << "\n## Lookup-table approximation on real-valued features\n\n"
            << "Features L1-normalised per pyramid level with SPM weights, C = " << np.C
            << "; errors of the decision values over all " << Xtn.rows() << " test images and "
            << exact.tasks().size() << " binary SVMs (exact mode accuracy "
            << pct(accuracy(r.data.test.labels, exact_pred, r.data.num_classes))
            << ").\n\n| knots | table MB | max error | mean error | max bound | mean bound | predictions changed | time per image |\n"
            << "|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  const std::size_t T = exact.tasks().size();
  const auto time_per_image = [&](const HikSvm& svm) {
    return bench::min_seconds(
               [&] {
                 for (Eigen::Index i = 0; i < Xtn.rows(); ++i) r.pred[static_cast<std::size_t>(i)] = svm.predict(Xtn.row(i).data());
               },
               r.opt.reps) /
           static_cast<double>(Xtn.rows());
  };
  for (int knots : {8, 16, 32, 64}) {
    HikSvm approx = exact;
    approx.set_evaluation(classifiers::HikEvaluation::table, knots);
    const kernels::HikSumTable bounds(exact.evaluator(), knots);
    std::vector<double> a(T), b(T), e(T);
    double max_err = 0, sum_err = 0, max_bound = 0, sum_bound = 0;
    int changed = 0;
    for (Eigen::Index i = 0; i < Xtn.rows(); ++i) {
      exact.decisions(Xtn.row(i).data(), a.data());
      approx.decisions(Xtn.row(i).data(), b.data());
      bounds.error_bound(Xtn.row(i).data(), e.data());
      for (std::size_t t = 0; t < T; ++t) {
        const double err = std::abs(a[t] - b[t]);
        if (err > e[t] + 1e-9) ++r.mismatches;  // the bound must hold
        max_err = std::max(max_err, err);
        sum_err += err;
        max_bound = std::max(max_bound, e[t]);
        sum_bound += e[t];
      }
      changed += approx.predict(Xtn.row(i).data()) != exact_pred[static_cast<std::size_t>(i)];
    }
    const double per = time_per_image(approx);
    const double cells = static_cast<double>(Xtn.rows()) * static_cast<double>(T);
    std::cout << "| " << knots << " | " << std::setprecision(1) << approx.prediction_memory_bytes() / 1e6 << " | "
              << std::scientific << std::setprecision(2) << max_err << " | " << sum_err / cells << " | " << max_bound
              << " | " << sum_bound / cells << std::fixed << " | " << changed << " | " << bench::format_seconds(per)
              << " |\n";
  }
  std::cout << "\nExact prediction on these features: " << bench::format_seconds(time_per_image(exact))
            << " per image, tables " << std::setprecision(1) << exact.prediction_memory_bytes() / 1e6 << " MB.\n";
}

void print_results(const Run& r) {
  std::cout << "\n## Ratios (ours / peer, below 1: ours is faster)\n\n";
  bench::print_markdown(std::cout, r.rows);
  std::cout << "\n## Models\n\n| model | training | prediction per image | mean per-class accuracy |\n|---|---|---|---|\n";
  for (const ModelRow& m : r.models) {
    std::cout << "| " << m.name << " | " << bench::format_seconds(m.train_s) << " | "
              << bench::format_seconds(m.predict_s) << " | " << pct(m.accuracy) << " |\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const bench::ComparisonArgs args = bench::parse_comparison_args(argc, argv);
    bench::print_machine(std::cout);
    Run r;
    r.opt = parse(args.rest);
    r.data = load_data(r.opt);
    const RowMatrixXf& X = r.data.train.X;
    const auto n = X.rows();
    const double nnz = static_cast<double>((X.array() != 0.0f).count()) / static_cast<double>(n);
    r.threads = tbb::info::default_concurrency();
    r.shape = std::to_string(n) + "x" + std::to_string(X.cols());
    r.pred.resize(static_cast<std::size_t>(r.data.test.X.rows()));
    std::cout << "# HIK SVM: ours vs LIBSVM (precomputed) vs cv::ml::SVM (INTER)\n\n"
              << "Data: " << r.data.description << "; " << n << " training and " << r.data.test.X.rows()
              << " test vectors of " << X.cols() << " dimensions, " << std::fixed << std::setprecision(1) << nnz
              << " non-zeros per vector on average, " << r.data.num_classes << " classes. C = " << r.opt.C
              << ", tolerance 1e-3. Ours uses " << r.threads << " threads unless marked 1 thread; the peers use one.\n\n";
    run_ours(r);
#if CENTRIST_HAVE_LIBSVM
    run_libsvm(r);
#else
    std::cout << "LIBSVM not found at configure time (apt-get install libsvm-dev): LIBSVM rows skipped.\n";
#endif
#if CENTRIST_HAVE_OPENCV_ML
    run_opencv(r);
#else
    std::cout << "OpenCV ml not found at configure time: cv::ml::SVM rows skipped.\n";
#endif
    print_results(r);
    table_approximation(r);
    std::cout << "\nOur kernel matrix alone: " << bench::format_seconds(r.ours_gram) << " (" << r.threads << " threads), "
              << bench::format_seconds(r.ours_gram_1) << " (1 thread); SVM solves on it: "
              << bench::format_seconds(r.ours_smo) << "; prediction tables " << std::setprecision(1)
              << r.ours.prediction_memory_bytes() / 1e6 << " MB (" << r.ours.support_vectors().rows()
              << " support vectors).\n"
              << "Checks: fast exact vs naive decision values on 50 test images, and table errors within their bound: "
              << r.mismatches << " failures.\n";
    if (args.json) bench::write_json(*args.json, r.rows);
    return r.mismatches == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "bench_svm_compare: " << e.what() << "\n";
    return 2;
  }
}
