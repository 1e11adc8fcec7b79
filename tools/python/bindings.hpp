// The parts of the centrist Python module (module.cpp puts them together),
// one per library area, and the helpers they share.
#pragma once

#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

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

/// A rows x cols float32 array whose buffer the caller fills (GIL held to
/// create it; filling needs no GIL).
pybind11::array_t<float> float_matrix(std::size_t rows, std::size_t cols);

/// The first row of a 1 x n matrix as a 1-D array when `single`, else the matrix.
pybind11::array squeeze_single(pybind11::array_t<float> matrix, bool single);

}  // namespace centrist::python
