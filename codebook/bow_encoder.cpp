#include "codebook/bow_encoder.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace centrist::codebook {

BowEncoder::BowEncoder(const Codebook& codebook, const BowParams& params, const AssignOptions& assign)
    : codebook_(codebook), params_(params), assign_(assign) {
  params_.validate();
  assign_.validate();
  if (codebook_.empty()) throw std::invalid_argument("BowEncoder: the codebook is empty (not trained or not loaded)");
  dimension_ = bow_dimension(codebook_.size(), params_.levels);
}

void BowEncoder::encode_words(const std::vector<int>& words, const std::vector<cv::Point>& centres, int width,
                              int height, float* out) const {
  if (words.size() != centres.size()) {
    throw std::invalid_argument("BowEncoder::encode_words: " + std::to_string(words.size()) + " words for " +
                                std::to_string(centres.size()) + " patches");
  }
  const PyramidAccumulator acc(params_.levels, width, height);
  std::fill(out, out + dimension_, 0.0f);
  acc.accumulate(words.data(), centres.data(), words.size(), codebook_.size(), out);
  normalize_pyramid(out, codebook_.size(), params_);
}

void BowEncoder::check_patch_size(int patch_size) const {
  if (patch_size != codebook_.dense_params().patch_size) {
    throw std::invalid_argument("BowEncoder::encode: descriptors of " + std::to_string(patch_size) + "x" +
                                std::to_string(patch_size) + " patches, but the codebook was trained on " +
                                std::to_string(codebook_.dense_params().patch_size) + "x" +
                                std::to_string(codebook_.dense_params().patch_size) + " patches");
  }
}

void BowEncoder::encode(const core::DenseDescriptors& d, float* out, std::vector<int>& words) const {
  if (d.count() == 0) throw std::invalid_argument("BowEncoder::encode: descriptors without patches");
  check_patch_size(d.patch_size);
  codebook_.assign(d, words, assign_);
  encode_words(words, d.centres, d.image_width, d.image_height, out);
}

std::vector<float> BowEncoder::encode(const core::DenseDescriptors& d) const {
  std::vector<float> v(dimension_);
  std::vector<int> words;
  encode(d, v.data(), words);
  return v;
}

std::vector<float> BowEncoder::encode_image(const cv::Mat1b& gray) const {
  return encode(core::dense_centrist(gray, codebook_.dense_params()));
}

RowMatrixXf BowEncoder::encode_all(const PackedDescriptors& set, Progress& progress) const {
  std::vector<std::size_t> all(set.image_count());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return encode_images(set, all, progress);
}

void BowEncoder::encode_rows(const PackedDescriptors& set, const std::vector<std::size_t>& images,
                             RowMatrixXf& out, ProgressTask& task) const {
  out.resize(static_cast<Eigen::Index>(images.size()), static_cast<Eigen::Index>(dimension_));
  struct Scratch {
    core::DenseDescriptors descriptors;
    std::vector<int> words;
  };
  tbb::enumerable_thread_specific<Scratch> scratch;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, images.size()), [&](const tbb::blocked_range<std::size_t>& r) {
    Scratch& s = scratch.local();
    for (std::size_t row = r.begin(); row != r.end(); ++row) {
      // Words straight from the sparse entries; the geometry for the pyramid.
      set.unpack_geometry(images[row], s.descriptors);
      check_patch_size(s.descriptors.patch_size);
      codebook_.assign_packed(set, images[row], s.words, assign_);
      encode_words(s.words, s.descriptors.centres, s.descriptors.image_width, s.descriptors.image_height,
                   out.row(static_cast<Eigen::Index>(row)).data());
    }
    task.advance(r.size());
  });
}

RowMatrixXf BowEncoder::encode_images(const PackedDescriptors& set, const std::vector<std::size_t>& images,
                                      Progress& progress) const {
  RowMatrixXf out;
  ProgressTask task(progress, "encoding images", images.size());
  encode_rows(set, images, out, task);
  return out;
}

void BowEncoder::encode_stored_batches(const DescriptorStore& store, const std::vector<std::size_t>& images,
                                       std::uint64_t batch_bytes, const EncodedBatchFn& fn, Progress& progress) const {
  ProgressTask task(progress, "encoding images", images.size());
  RowMatrixXf rows;
  store.for_each_batch(images, batch_bytes, [&](const PackedDescriptors& set, const std::vector<std::size_t>& batch,
                                                std::size_t first) {
    encode_rows(set, batch, rows, task);
    fn(rows, first);
  });
}

RowMatrixXf BowEncoder::encode_stored(const DescriptorStore& store, const std::vector<std::size_t>& images,
                                      std::uint64_t batch_bytes, Progress& progress) const {
  RowMatrixXf out(static_cast<Eigen::Index>(images.size()), static_cast<Eigen::Index>(dimension_));
  encode_stored_batches(store, images, batch_bytes, [&](const RowMatrixXf& rows, std::size_t first) {
    out.middleRows(static_cast<Eigen::Index>(first), rows.rows()) = rows;
  }, progress);
  return out;
}

}  // namespace centrist::codebook
