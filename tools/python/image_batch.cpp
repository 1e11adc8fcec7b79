#include <tbb/parallel_for.h>

#include "tools/python/bindings.hpp"

namespace py = pybind11;

namespace centrist::python {

GrayView gray_view(py::handle image) {
  GrayView v{array_image(image, "image"), {}};
  py::gil_scoped_release nogil;
  v.gray = gray8(v.source.mat);
  return v;
}

ImageBatch image_batch(py::handle images) {
  ImageBatch batch;
  if (is_single_image(images)) {
    batch.single = true;
    batch.images.push_back(array_image(images, "image"));
  } else {
    batch.images = array_images(images);
  }
  return batch;
}

std::vector<cv::Mat1b> gray_images(const std::vector<ArrayImage>& images) {
  std::vector<cv::Mat1b> gray(images.size());
  tbb::parallel_for(std::size_t{0}, images.size(), [&](std::size_t i) { gray[i] = gray8(images[i].mat); });
  return gray;
}

std::vector<cv::Mat> library_inputs(const std::vector<ArrayImage>& images) {
  std::vector<cv::Mat> inputs(images.size());
  tbb::parallel_for(std::size_t{0}, images.size(), [&](std::size_t i) { inputs[i] = model_input(images[i].mat); });
  return inputs;
}

void warn_skipped(const std::string& message) {
  if (PyErr_WarnEx(PyExc_UserWarning, ("skipped " + message).c_str(), 1) != 0) throw py::error_already_set();
}

py::array_t<float> float_matrix(std::size_t rows, std::size_t cols) {
  return py::array_t<float>({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
}

py::array squeeze_single(py::array_t<float> matrix, bool single) {
  if (!single) return matrix;
  return py::array(matrix.attr("__getitem__")(0));  // a view of row 0
}

}  // namespace centrist::python
