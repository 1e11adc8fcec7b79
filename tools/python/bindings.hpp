// The parts of the centrist Python module (module.cpp puts them together),
// one per library area, and the helpers they share.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl/filesystem.h>
#include <tbb/parallel_for.h>

#include "core/model_file.hpp"

#include "tools/python/numpy_image.hpp"

namespace centrist::python {

void bind_core(pybind11::module_& m);      // images, census transform, CENTRIST, dense grid, threads
void bind_codebook(pybind11::module_& m);  // Codebook, BowEncoder
void bind_pact(pybind11::module_& m);      // SpatialPact
void bind_model(pybind11::module_& m);     // Model
void bind_train(pybind11::module_& m);     // train, train_images, train_options

/// An image's 8-bit gray pixels and the array (or its converted copy) they
/// may point into. Destroy it with the GIL held.
struct GrayView {
  ArrayImage source;
  cv::Mat1b gray;
};
/// gray8 of one image (computed without the GIL). @throws as array_image.
GrayView gray_view(pybind11::handle image);

/// One image or many, as the functions that take either receive them.
struct ImageBatch {
  std::vector<ArrayImage> images;
  bool single = false;  ///< one image was given (results without the batch axis)
};
/// See is_single_image and array_images. @throws as they do.
ImageBatch image_batch(pybind11::handle images);

/// The 8-bit gray images of a batch (colour converted in parallel; call
/// without the GIL).
std::vector<cv::Mat1b> gray_images(const std::vector<ArrayImage>& images);

/// The images as the library's image functions take them (core::prepare_image,
/// Model::predict): gray ones as they are, colour ones made gray by gray8 (in
/// parallel; call without the GIL).
std::vector<cv::Mat> library_inputs(const std::vector<ArrayImage>& images);

/// warnings.warn("skipped <message>") (a UserWarning), as the CLI prints
/// "centrist: skipped <message>". GIL held. @throws error_already_set when
/// warnings are errors.
void warn_skipped(const std::string& message);

/// A rows x cols float32 array whose buffer the caller fills (GIL held to
/// create it; filling needs no GIL).
pybind11::array_t<float> float_matrix(std::size_t rows, std::size_t cols);

/// The first row of a 1 x n matrix as a 1-D array when `single`, else the matrix.
pybind11::array squeeze_single(pybind11::array_t<float> matrix, bool single);

/// One row of `dimension` floats per image of `images` (one image: a 1-D
/// array), computed without the GIL in parallel: prepare(batch) gives the
/// inputs (a vector), row(input) a std::vector<float> of `dimension` values.
template <class Prepare, class Row>
pybind11::array rows_per_image(pybind11::handle images, std::size_t dimension, const Prepare& prepare, const Row& row) {
  const ImageBatch batch = image_batch(images);
  pybind11::array_t<float> out = float_matrix(batch.images.size(), dimension);
  float* rows = out.mutable_data();
  {
    pybind11::gil_scoped_release nogil;
    const auto inputs = prepare(batch);
    tbb::parallel_for(std::size_t{0}, inputs.size(), [&](std::size_t i) {
      const std::vector<float> v = row(inputs[i]);
      std::copy(v.begin(), v.end(), rows + i * dimension);
    });
  }
  return squeeze_single(out, batch.single);
}

/// The static T::load(path) as `load` and T::save(path, archive) as `save`
/// ("binary", "text" or "xml"), both without the GIL.
template <class T>
void bind_file_io(pybind11::class_<T>& c, const char* load_doc) {
  using namespace pybind11::literals;
  c.def_static(
       "load",
       [](const std::filesystem::path& file) {
         pybind11::gil_scoped_release nogil;
         return T::load(file);
       },
       "path"_a, load_doc)
      .def(
          "save",
          [](const T& t, const std::filesystem::path& file, const std::string& archive) {
            const core::ArchiveFormat format = core::archive_format_from_string(archive);
            pybind11::gil_scoped_release nogil;
            t.save(file, format);
          },
          "path"_a, "archive"_a = "binary", "Writes atomically; archive: binary, text or xml.");
}

}  // namespace centrist::python
