#include "core/spatial_pact.hpp"

#include <algorithm>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "core/centrist.hpp"
#include "core/spatial_pyramid.hpp"
#include "core/text_format.hpp"

namespace centrist::core {
namespace {

// Images per leaf of the deterministic reduction: the split tree depends on
// this and on the image count only, never on the number of threads.
constexpr std::size_t kMomentGrain = 8;

struct Moments {
  Eigen::MatrixXd gray;   // lower triangle of sum x x^T
  Eigen::MatrixXd sobel;  // same on the Sobel image (0 x 0 without Sobel)
};

void check_image(const cv::Mat1b& image, int levels, const char* where, std::size_t index) {
  try {
    if (image.empty()) throw std::invalid_argument("empty image");
    (void)pact_geometry(image.size(), levels);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(where) + ": image " + std::to_string(index) + ": " + e.what());
  }
}

// Adds the blocks' second moments (lower triangle) of one image's channel.
void add_moments(const PactBlocks& blocks, Eigen::MatrixXd& acc) {
  const Eigen::Map<const RowMatrixF> x(blocks.centrist.data(), blocks.count, kPactBins);
  acc.selfadjointView<Eigen::Lower>().rankUpdate(x.transpose().cast<double>());
}

// The share of `whole` that `part` is (0 for an empty whole).
std::string percent(double part, double whole) { return format_percent(whole > 0 ? part / whole : 0.0); }

}  // namespace

void PactParams::validate() const {
  if (levels < 0 || levels > 6) {
    throw std::invalid_argument("PactParams: levels must be in [0, 6], got " + std::to_string(levels));
  }
  if (components < 1 || components > kPactBins - 1) {
    throw std::invalid_argument("PactParams: components must be in [1, " + std::to_string(kPactBins - 1) +
                                "], got " + std::to_string(components));
  }
  if (pca_images_per_class < 1) {
    throw std::invalid_argument("PactParams: pca_images_per_class must be >= 1, got " +
                                std::to_string(pca_images_per_class));
  }
}

int SpatialPact::dimension_for(const PactParams& params) {
  params.validate();
  return (params.sobel ? 2 : 1) * pyramid_block_count(params.levels) *
         (params.components + (params.block_stats ? 2 : 0));
}

int SpatialPact::block_count() const { return pyramid_block_count(params_.levels); }

namespace {

// Sums the blocks' second moments over `count` images, blocks_of(i, scratch)
// giving image i's blocks (computed into scratch, or cached), with a fixed
// reduction tree.
template <class BlocksOf>
Moments sum_moments(std::size_t count, bool sobel, BlocksOf blocks_of, Progress& progress) {
  const Eigen::Index d = kPactBins;
  Moments identity;
  identity.gray = Eigen::MatrixXd::Zero(d, d);
  if (sobel) identity.sobel = Eigen::MatrixXd::Zero(d, d);
  ProgressTask task(progress, "PACT: PCA moments", count);
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, count, kMomentGrain), identity,
      [&](const tbb::blocked_range<std::size_t>& r, Moments acc) {
        PactImageBlocks scratch;
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const PactImageBlocks& blocks = blocks_of(i, scratch);
          add_moments(blocks.gray, acc.gray);
          if (sobel) add_moments(blocks.sobel, acc.sobel);
          task.advance();
        }
        return acc;
      },
      [](Moments a, const Moments& b) {
        a.gray += b.gray;
        if (b.sobel.size() != 0) a.sobel += b.sobel;
        return a;
      });
}

}  // namespace

PactImageBlocks pact_image_blocks(const cv::Mat1b& gray, int levels, bool sobel) {
  PactImageBlocks blocks;
  pact_blocks(gray, levels, blocks.gray);
  if (sobel) pact_blocks(sobel_magnitude(gray), levels, blocks.sobel);
  return blocks;
}

SpatialPact SpatialPact::fit(const Eigen::MatrixXd& gray_moments, const Eigen::MatrixXd& sobel_moments,
                             const PactParams& params, Progress& progress) {
  SpatialPact pact;
  pact.params_ = params;
  pact.basis_ = PcaBasis::fit(gray_moments, params.components);
  std::string summary = "PACT basis: " + std::to_string(params.components) + " components keep " +
                        percent(pact.basis_.eigenvalues().sum(), pact.basis_.total_energy()) +
                        " of the block energy";
  if (params.sobel) {
    pact.sobel_basis_ = PcaBasis::fit(sobel_moments, params.components);
    summary += " (Sobel: " + percent(pact.sobel_basis_.eigenvalues().sum(), pact.sobel_basis_.total_energy()) + ")";
  }
  progress.note(summary);
  return pact;
}

SpatialPact SpatialPact::train(const std::vector<cv::Mat1b>& images, const PactParams& params, Progress& progress) {
  params.validate();
  if (images.empty()) throw std::invalid_argument("SpatialPact::train: no training images");
  for (std::size_t i = 0; i < images.size(); ++i) check_image(images[i], params.levels, "SpatialPact::train", i);
  const auto blocks_of = [&](std::size_t i, PactImageBlocks& scratch) -> const PactImageBlocks& {
    pact_blocks(images[i], params.levels, scratch.gray);
    if (params.sobel) pact_blocks(sobel_magnitude(images[i]), params.levels, scratch.sobel);
    return scratch;
  };
  const Moments total = sum_moments(images.size(), params.sobel, blocks_of, progress);
  return fit(total.gray, total.sobel, params, progress);
}

SpatialPact SpatialPact::train_from_blocks(const std::vector<const PactImageBlocks*>& blocks, const PactParams& params,
                                           Progress& progress) {
  params.validate();
  if (blocks.empty()) throw std::invalid_argument("SpatialPact::train_from_blocks: no training images");
  SpatialPact shape;
  shape.params_ = params;
  for (const PactImageBlocks* b : blocks) shape.check_blocks(*b, "SpatialPact::train_from_blocks");
  const auto blocks_of = [&](std::size_t i, PactImageBlocks&) -> const PactImageBlocks& { return *blocks[i]; };
  const Moments total = sum_moments(blocks.size(), params.sobel, blocks_of, progress);
  return fit(total.gray, total.sobel, params, progress);
}

void SpatialPact::check_blocks(const PactImageBlocks& blocks, const char* where) const {
  const int count = pyramid_block_count(params_.levels);
  const auto fits = [count](const PactBlocks& b) {
    return b.count == count && b.centrist.size() == static_cast<std::size_t>(count) * kPactBins &&
           b.mean.size() == static_cast<std::size_t>(count) && b.stddev.size() == static_cast<std::size_t>(count);
  };
  if (!fits(blocks.gray) || (params_.sobel && !fits(blocks.sobel))) {
    throw std::invalid_argument(std::string(where) + ": blocks of another pyramid (" + std::to_string(blocks.gray.count) +
                                " blocks" + (params_.sobel && blocks.sobel.count == 0 ? ", no Sobel channel" : "") +
                                ") for L = " + std::to_string(params_.levels) + " (" + std::to_string(count) +
                                " blocks)" + (params_.sobel ? " with Sobel" : ""));
  }
}

void SpatialPact::project_channel(const PactBlocks& blocks, const PcaBasis& basis, float* out) const {
  const int c = params_.components;
  const int stride = block_dimension();
  const Eigen::Map<const RowMatrixF> x(blocks.centrist.data(), blocks.count, kPactBins);
  Eigen::Map<RowMatrixF, 0, Eigen::OuterStride<>> coords(out, blocks.count, c, Eigen::OuterStride<>(stride));
  coords.noalias() = x * basis.basis().transpose();
  if (params_.block_stats) {
    for (int b = 0; b < blocks.count; ++b) {
      out[static_cast<std::size_t>(b) * stride + c] = blocks.mean[static_cast<std::size_t>(b)];
      out[static_cast<std::size_t>(b) * stride + c + 1] = blocks.stddev[static_cast<std::size_t>(b)];
    }
  }
}

void SpatialPact::describe(const PactImageBlocks& blocks, float* out) const {
  if (!trained()) throw std::invalid_argument("SpatialPact::describe: the encoder is not trained");
  check_blocks(blocks, "SpatialPact::describe");
  project_channel(blocks.gray, basis_, out);
  if (params_.sobel) {
    const std::size_t half = static_cast<std::size_t>(block_count()) * block_dimension();
    project_channel(blocks.sobel, sobel_basis_, out + half);
  }
}

RowMatrixF SpatialPact::describe_all_blocks(const std::vector<const PactImageBlocks*>& blocks, Progress& progress) const {
  if (!trained()) throw std::invalid_argument("SpatialPact::describe_all_blocks: the encoder is not trained");
  for (const PactImageBlocks* b : blocks) check_blocks(*b, "SpatialPact::describe_all_blocks");
  RowMatrixF features(static_cast<Eigen::Index>(blocks.size()), dimension());
  ProgressTask task(progress, "PACT: projecting blocks", blocks.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks.size()), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      describe(*blocks[i], features.row(static_cast<Eigen::Index>(i)).data());
      task.advance();
    }
  });
  return features;
}

void SpatialPact::describe(const cv::Mat1b& gray, float* out) const {
  if (!trained()) throw std::invalid_argument("SpatialPact::describe: the encoder is not trained");
  if (gray.empty()) throw std::invalid_argument("SpatialPact::describe: empty image");
  describe(pact_image_blocks(gray, params_.levels, params_.sobel), out);
}

std::vector<float> SpatialPact::describe(const cv::Mat1b& gray) const {
  std::vector<float> out(static_cast<std::size_t>(dimension()));
  describe(gray, out.data());
  return out;
}

RowMatrixF SpatialPact::describe_all(const std::vector<cv::Mat1b>& images, Progress& progress) const {
  if (!trained()) throw std::invalid_argument("SpatialPact::describe_all: the encoder is not trained");
  for (std::size_t i = 0; i < images.size(); ++i) check_image(images[i], params_.levels, "SpatialPact::describe_all", i);
  RowMatrixF features(static_cast<Eigen::Index>(images.size()), dimension());
  ProgressTask task(progress, "PACT: describing images", images.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, images.size()), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      describe(images[i], features.row(static_cast<Eigen::Index>(i)).data());
      task.advance();
    }
  });
  return features;
}

void SpatialPact::save(const std::filesystem::path& file, ArchiveFormat archive) const {
  if (!trained()) throw std::invalid_argument("SpatialPact::save: cannot save an untrained encoder");
  save_object(file, kPactKind, *this, archive);
}

SpatialPact SpatialPact::load(const std::filesystem::path& file) { return load_object<SpatialPact>(file, kPactKind); }

void SpatialPact::check_loaded() const {
  params_.validate();
  const auto fits = [&](const PcaBasis& b) { return b.components() == params_.components && b.dimension() == kPactBins; };
  if (!fits(basis_)) {
    throw std::runtime_error("SpatialPact: basis is " + std::to_string(basis_.components()) + "x" +
                             std::to_string(basis_.dimension()) + ", expected " + std::to_string(params_.components) +
                             "x" + std::to_string(kPactBins));
  }
  if (params_.sobel ? !fits(sobel_basis_) : !sobel_basis_.empty()) {
    throw std::runtime_error("SpatialPact: Sobel basis does not match the sobel flag and components");
  }
}

std::vector<std::size_t> pca_training_indices(const Dataset& data, const std::vector<std::size_t>& candidates,
                                              std::size_t per_class) {
  if (per_class == 0) throw std::invalid_argument("pca_training_indices: per_class must be >= 1");
  std::vector<std::size_t> sorted = candidates;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  std::vector<std::size_t> taken(data.class_names.size(), 0);
  std::vector<std::size_t> out;
  for (const std::size_t i : sorted) {
    if (i >= data.images.size()) {
      throw std::invalid_argument("pca_training_indices: index " + std::to_string(i) + " outside the dataset (" +
                                  std::to_string(data.images.size()) + " images)");
    }
    const auto label = static_cast<std::size_t>(data.images[i].label);
    if (label >= taken.size()) taken.resize(label + 1, 0);
    if (taken[label] < per_class) {
      ++taken[label];
      out.push_back(i);
    }
  }
  return out;
}

}  // namespace centrist::core
