// centrist.load_gray, decode_gray, to_gray, census_transform, centrist,
// sobel_magnitude, dense_centrist (DenseDescriptors) and ThreadLimit.
#include <memory>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <tbb/global_control.h>

#include <tbb/parallel_for.h>

#include "core/census_transform.hpp"
#include "core/centrist.hpp"
#include "core/dataset.hpp"
#include "core/errors.hpp"
#include "core/dense_grid.hpp"
#include "core/image.hpp"
#include "core/image_input.hpp"
#include "tools/python/bindings.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace centrist::python {
namespace {

// A 1-D or 2-D view of a vector held by the Python object `owner` (no copy).
template <class T>
py::array view(const T* data, std::vector<py::ssize_t> shape, py::handle owner) {
  return py::array_t<T>(std::move(shape), data, owner);
}

// f(gray) -> gray image, as a function of a NumPy image computed without the GIL.
template <class F>
auto gray_function(F f) {
  return [f](py::handle image) {
    const GrayView g = gray_view(image);
    cv::Mat1b out;
    {
      py::gil_scoped_release nogil;
      out = f(g.gray);
    }
    return gray_to_numpy(out);
  };
}

py::array_t<std::uint32_t> centrist_of(py::handle image) {
  const GrayView g = gray_view(image);
  core::Histogram256 h;
  {
    py::gil_scoped_release nogil;
    const cv::Mat1b ct = core::census_transform(g.gray);
    h = core::centrist_histogram(ct, cv::Rect(0, 0, ct.cols, ct.rows));
  }
  return py::array_t<std::uint32_t>(core::kCentristBins, h.data());
}

void bind_dense(py::module_& m) {
  py::class_<core::DenseDescriptors>(m, "DenseDescriptors",
                                     "Dense CENTRIST patches of one image (dense_centrist); arrays are views.")
      .def("__len__", &core::DenseDescriptors::count)
      .def_property_readonly(
          "histograms",
          [](py::object self) {
            const auto& d = self.cast<const core::DenseDescriptors&>();
            return view(d.histograms.data(), {static_cast<py::ssize_t>(d.count()), core::kCentristBins}, self);
          },
          "count x 256 uint16: one patch histogram per row, row-major grid order")
      .def_property_readonly(
          "centres",
          [](py::object self) {
            const auto& d = self.cast<const core::DenseDescriptors&>();
            return view(reinterpret_cast<const int*>(d.centres.data()), {static_cast<py::ssize_t>(d.count()), 2}, self);
          },
          "count x 2 int32: (x, y) patch centres in image coordinates")
      .def_property_readonly(
          "variances",
          [](py::object self) {
            const auto& d = self.cast<const core::DenseDescriptors&>();
            return view(d.variances.data(), {static_cast<py::ssize_t>(d.count())}, self);
          },
          "pixel variance under each patch (float32)")
      .def_property_readonly("grid_shape", [](const core::DenseDescriptors& d) { return py::make_tuple(d.grid_rows, d.grid_cols); })
      .def_property_readonly("image_shape", [](const core::DenseDescriptors& d) { return py::make_tuple(d.image_height, d.image_width); })
      .def_readonly("patch_size", &core::DenseDescriptors::patch_size)
      .def("__repr__", [](const core::DenseDescriptors& d) {
        return "<centrist.DenseDescriptors " + std::to_string(d.count()) + " patches of " +
               std::to_string(d.patch_size) + "x" + std::to_string(d.patch_size) + ", grid " +
               std::to_string(d.grid_rows) + "x" + std::to_string(d.grid_cols) + ">";
      });
  const core::DenseParams defaults;
  m.def(
      "dense_centrist",
      [](py::handle image, int patch_size, int step) {
        const GrayView g = gray_view(image);
        const core::DenseParams params{patch_size, step};
        py::gil_scoped_release nogil;
        return core::dense_centrist(g.gray, params);
      },
      "image"_a, "patch_size"_a = defaults.patch_size, "step"_a = defaults.step,
      "CENTRIST of every patch_size x patch_size patch on a grid of `step` pixels (16 and 8: Wu & Rehg IV-E).\n"
      "Raises ValueError when the image is smaller than one patch plus the census border.");
}

// Every image of a class-per-folder dataset (decoded in parallel) and the
// class name of each; unreadable ones are skipped with a UserWarning.
py::tuple load_dataset(const std::filesystem::path& root) {
  core::Dataset data;
  std::vector<cv::Mat1b> gray;
  std::vector<std::string> errors;
  {
    py::gil_scoped_release nogil;
    data = core::scan_dataset(root);
    gray.resize(data.images.size());
    errors.resize(data.images.size());
    tbb::parallel_for(std::size_t{0}, data.images.size(), [&](std::size_t i) {
      try {
        gray[i] = core::load_gray(data.images[i].path);
      } catch (const InputError& e) {
        errors[i] = e.what();
      }
    });
  }
  py::list images, labels;
  for (std::size_t i = 0; i < gray.size(); ++i) {
    if (!errors[i].empty()) {
      warn_skipped(errors[i]);
      continue;
    }
    images.append(gray_to_numpy(gray[i]));
    labels.append(data.class_names[static_cast<std::size_t>(data.images[i].label)]);
  }
  return py::make_tuple(images, py::module_::import("numpy").attr("array")(labels));
}

// tbb::global_control for a `with` block: results do not depend on it.
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads) : threads_(threads) {
    if (threads < 1) throw py::value_error("ThreadLimit: threads must be >= 1, got " + std::to_string(threads));
  }
  void enter() {
    control_ = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                     static_cast<std::size_t>(threads_));
  }
  void exit() { control_.reset(); }
  int threads() const { return threads_; }

 private:
  int threads_;
  std::unique_ptr<tbb::global_control> control_;
};

}  // namespace

void bind_core(py::module_& m) {
  m.def(
      "load_gray",
      [](const std::filesystem::path& file) {
        cv::Mat1b gray;
        {
          py::gil_scoped_release nogil;
          gray = core::load_gray(file);
        }
        return gray_to_numpy(gray);
      },
      "path"_a,
      "Reads an image file (any format OpenCV decodes, EXIF orientation applied) as an H x W uint8 gray array at "
      "its own size (a model brings it to its working resolution).\n"
      "Raises FileNotFoundError, or InputError for an unreadable or truncated image.");
  m.def(
      "decode_gray",
      [](const py::bytes& data, const std::filesystem::path& name) {
        const std::string_view view(data);
        const std::vector<unsigned char> bytes(view.begin(), view.end());
        cv::Mat1b gray;
        {
          py::gil_scoped_release nogil;
          gray = core::decode_gray(bytes, name);
        }
        return gray_to_numpy(gray);
      },
      "data"_a, "name"_a = "<bytes>",
      "load_gray for the bytes of an encoded image (`name` is used in errors).");
  m.def(
      "to_gray", [](py::handle image) { return gray_to_numpy(gray_view(image).gray.clone()); }, "image"_a,
      "The 8-bit gray image the library describes: RGB(A) to gray, uint16 / 257, float * 255.");
  m.def(
      "prepare_image",
      [](py::handle image, int resolution, int min_side) {
        const ArrayImage a = array_image(image, "image");
        const core::ImageParams params{core::WorkingResolution{resolution}, min_side};
        params.validate();
        cv::Mat1b gray;
        {
          py::gil_scoped_release nogil;
          gray = core::prepare_image(model_input(a.mat), params, "image");
        }
        return gray_to_numpy(gray.data == a.mat.data ? cv::Mat1b(gray.clone()) : gray);
      },
      "image"_a, "resolution"_a = 0, "min_side"_a = core::kMinImageSide,
      "The gray image the library describes: 8-bit gray, resized so that sqrt(width x height) = resolution "
      "(0: native; Model.resolution, Codebook.resolution), after the size checks.");
  m.def("census_transform", gray_function(core::census_transform), "image"_a,
        "Census transform (SPEC 1): (H-2) x (W-2) uint8, value (y, x) for image pixel (y+1, x+1), bit 1 when the "
        "pixel >= its neighbour, MSB first.");
  m.def("centrist", &centrist_of, "image"_a,
        "CENTRIST: the 256-bin histogram (uint32) of the census transform of the whole image (crop the array for "
        "a region: a[y0:y1, x0:x1] is not copied).");
  m.def("sobel_magnitude", gray_function(core::sobel_magnitude), "image"_a,
        "Sobel gradient magnitude rescaled to a maximum of 255 (the Sobel variant's input).");
  m.def("load_dataset", &load_dataset, "data_dir"_a,
        "(images, labels): every image of a dataset folder (one sub-folder per class, files sorted by name) as "
        "uint8 gray arrays, and a NumPy array of their class names.");
  bind_dense(m);
  py::class_<ThreadLimit>(m, "ThreadLimit",
                          "with centrist.ThreadLimit(2): ... runs the library on at most 2 threads (results do not "
                          "depend on it).")
      .def(py::init<int>(), "threads"_a)
      .def("__enter__", [](ThreadLimit& t) -> ThreadLimit& { t.enter(); return t; }, py::return_value_policy::reference)
      .def("__exit__", [](ThreadLimit& t, py::args) { t.exit(); })
      .def_property_readonly("threads", &ThreadLimit::threads);
}

}  // namespace centrist::python
