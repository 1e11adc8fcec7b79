// NumPy arrays as OpenCV images at the Python boundary.
//
// Accepted images: 2-D (H x W) or 3-D (H x W x C, C = 1, 3 or 4) arrays of
// uint8, uint16 or float32 (values in [0, 1], as core::to_gray8 reads them);
// float64 is converted to float32 once. Colour arrays are RGB / RGBA, the
// NumPy convention (PIL, imageio, matplotlib, scikit-image): their gray image
// is exactly the one the C++ library makes from the same pixels in OpenCV's
// BGR order.
//
//   ArrayImage a = array_image(obj, "image");      // GIL held: wraps, no copy
//   { py::gil_scoped_release nogil; model.predict(model_input(a.mat)); }
//
// No copy: an array whose pixels are contiguous within each row (any positive
// row stride, so a crop a[y0:y1, x0:x1] of a C-contiguous image too) becomes a
// cv::Mat header over its buffer. Other layouts (negative or gapped strides,
// non-native byte order) are copied once into a C-contiguous array.
// Float images are checked for NaN and infinity (one pass, float only).
//
// Errors: TypeError for an object that is not an array or has an unsupported
// dtype; ValueError for a wrong shape, an empty image or non-finite values.
// Messages name the image (`what`: "image", "images[3]").
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace centrist::python {

/// A cv::Mat over an array's pixels (or over its one converted copy) and the
/// array that owns them. Destroy it with the GIL held.
struct ArrayImage {
  cv::Mat mat;            ///< H x W x C; depth 8U, 16U or 32F; 1, 3 or 4 channels
  pybind11::array owner;  ///< keeps the pixels alive
};

/// One image. @throws pybind11::type_error, pybind11::value_error (see the file comment).
ArrayImage array_image(pybind11::handle object, const std::string& what);

/// Whether `object` is one image rather than a collection: an ndarray of 2
/// dimensions, or of 3 whose last one is 1, 3 or 4 (a stack of gray images
/// that narrow could not be described anyway).
bool is_single_image(pybind11::handle object);

/// Many images: any iterable of images (list, tuple, object array) or a
/// stacked array (N x H x W or N x H x W x C).
/// @throws pybind11::type_error for a string, a scipy.sparse matrix or a
///         non-iterable; the errors of array_image naming images[i].
std::vector<ArrayImage> array_images(pybind11::handle images, const char* what = "images");

/// 8-bit gray (the GIL is not needed): RGB(A) to gray, any depth to 8 bit
/// (core::to_gray8). 8-bit gray images with contiguous rows are not copied.
cv::Mat1b gray8(const cv::Mat& image);

/// What Model::predict / Model::features take: gray images as they are (the
/// model converts their depth), colour images made gray by gray8.
cv::Mat model_input(const cv::Mat& image);

/// A gray image as a NumPy uint8 array that owns a copy of the pixels.
pybind11::array_t<std::uint8_t> gray_to_numpy(const cv::Mat1b& gray);

}  // namespace centrist::python
