#include "tools/python/numpy_image.hpp"

#include <opencv2/imgproc.hpp>

#include "core/image.hpp"

namespace py = pybind11;

namespace centrist::python {
namespace {

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// OpenCV depth of a supported dtype (any byte order), -1 for float64
// (converted), -2 otherwise.
int cv_depth(const py::dtype& dt) {
  const char kind = dt.kind();
  const py::ssize_t size = dt.itemsize();
  if (kind == 'u' && size == 1) return CV_8U;
  if (kind == 'u' && size == 2) return CV_16U;
  if (kind == 'f' && size == 4) return CV_32F;
  if (kind == 'f' && size == 8) return -1;
  return -2;
}

// Pixels contiguous within rows, rows at a positive stride OpenCV can hold
// (a multiple of the element size): wrappable without a copy.
bool wrappable(const py::array& a) {
  const py::ssize_t item = a.itemsize();
  const py::ssize_t channels = a.ndim() == 3 ? a.shape(2) : 1;
  if (a.ndim() == 3 && a.shape(2) > 1 && a.strides(2) != item) return false;
  if (a.shape(1) > 1 && a.strides(1) != item * channels) return false;
  if (a.shape(0) > 1 && (a.strides(0) < item * channels * a.shape(1) || a.strides(0) % item != 0)) return false;
  return a.dtype().attr("isnative").cast<bool>();
}

}  // namespace

bool is_single_image(py::handle object) {
  if (!py::isinstance<py::array>(object)) return false;
  const auto a = py::reinterpret_borrow<py::array>(object);
  if (a.dtype().kind() == 'O') return false;
  return a.ndim() == 2 || (a.ndim() == 3 && (a.shape(2) == 1 || a.shape(2) == 3 || a.shape(2) == 4));
}

ArrayImage array_image(py::handle object, const std::string& what) {
  if (!py::isinstance<py::array>(object)) {
    throw py::type_error(what + ": expected a NumPy array (H x W or H x W x C), got " +
                         std::string(py::str(py::type::handle_of(object).attr("__name__"))));
  }
  auto a = py::reinterpret_borrow<py::array>(object);
  int depth = cv_depth(a.dtype());
  if (depth == -2) {
    throw py::type_error(what + ": unsupported dtype " + std::string(py::str(a.dtype())) +
                         " (expected uint8, uint16, or float32/float64 with values in [0, 1])");
  }
  if (a.ndim() != 2 && a.ndim() != 3) {
    throw py::value_error(what + ": expected a 2-D (H x W) or 3-D (H x W x C) image, got shape " + shape_text(a));
  }
  if (a.size() == 0) throw py::value_error(what + ": empty image (shape " + shape_text(a) + ")");
  const int channels = a.ndim() == 3 ? static_cast<int>(a.shape(2)) : 1;
  if (channels != 1 && channels != 3 && channels != 4) {
    throw py::value_error(what + ": " + std::to_string(channels) +
                          " channels (expected 1 gray, 3 RGB or 4 RGBA), shape " + shape_text(a));
  }
  if (depth == -1) {
    a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
    depth = CV_32F;
  } else if (!wrappable(a)) {
    // One copy: np.ascontiguousarray in the native byte order.
    a = py::module_::import("numpy").attr("ascontiguousarray")(a, a.dtype().attr("newbyteorder")("="));
  }
  ArrayImage image;
  const int rows = static_cast<int>(a.shape(0));
  const int cols = static_cast<int>(a.shape(1));
  const auto step = static_cast<std::size_t>(rows > 1 ? a.strides(0) : a.itemsize() * channels * cols);
  image.mat = cv::Mat(rows, cols, CV_MAKETYPE(depth, channels), const_cast<void*>(a.data()), step);
  if (depth == CV_32F && !cv::checkRange(image.mat, true)) {
    throw py::value_error(what + ": the image contains NaN or infinity");
  }
  image.owner = std::move(a);
  return image;
}

std::vector<ArrayImage> array_images(py::handle images, const char* what) {
  if (py::isinstance<py::str>(images) || py::isinstance<py::bytes>(images)) {
    throw py::type_error(std::string(what) + ": expected a sequence of images, got a string");
  }
  if (py::hasattr(images, "tocsr") && py::hasattr(images, "nnz")) {
    throw py::type_error(std::string(what) +
                         ": sparse matrices are not supported; pass a sequence of images (NumPy arrays)");
  }
  if (!py::isinstance<py::iterable>(images)) {
    throw py::type_error(std::string(what) + ": expected a sequence of images, got " +
                         std::string(py::str(py::type::handle_of(images).attr("__name__"))));
  }
  if (py::isinstance<py::array>(images)) {
    const auto a = py::reinterpret_borrow<py::array>(images);
    if (a.dtype().kind() != 'O' && a.ndim() < 3) {
      throw py::value_error(std::string(what) + ": expected a sequence of images (a list, or an N x H x W [x C] "
                            "array), got an array of shape " + shape_text(a));
    }
  }
  std::vector<ArrayImage> out;
  if (py::hasattr(images, "__len__")) out.reserve(py::len(images));
  for (py::handle item : images) {
    out.push_back(array_image(item, std::string(what) + "[" + std::to_string(out.size()) + "]"));
  }
  return out;
}

cv::Mat1b gray8(const cv::Mat& image) {
  if (image.channels() == 1) return core::to_gray8(image);
  if (image.depth() == CV_8U) {
    // OpenCV's RGB and BGR conversions apply the same weights to the same
    // channels, so this is to_gray8 of the image in BGR order, bit for bit.
    cv::Mat1b gray;
    cv::cvtColor(image, gray, image.channels() == 3 ? cv::COLOR_RGB2GRAY : cv::COLOR_RGBA2GRAY);
    return gray;
  }
  // to_gray8 converts the depth before the colour: keep its order exactly.
  cv::Mat bgr;
  cv::cvtColor(image, bgr, image.channels() == 3 ? cv::COLOR_RGB2BGR : cv::COLOR_RGBA2BGRA);
  return core::to_gray8(bgr);
}

cv::Mat model_input(const cv::Mat& image) { return image.channels() == 1 ? image : cv::Mat(gray8(image)); }

py::array_t<std::uint8_t> gray_to_numpy(const cv::Mat1b& gray) {
  // The array shares the Mat's reference-counted pixels: no copy.
  auto* keep = new cv::Mat1b(gray.isContinuous() ? gray : cv::Mat1b(gray.clone()));
  py::capsule owner(keep, [](void* p) { delete static_cast<cv::Mat1b*>(p); });
  return py::array_t<std::uint8_t>({keep->rows, keep->cols}, {static_cast<py::ssize_t>(keep->step[0]), py::ssize_t{1}},
                                   keep->data, owner);
}

}  // namespace centrist::python
