// centrist.SpatialPact: the spatial PACT encoder (train / describe / save / load).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "core/spatial_pact.hpp"
#include "tools/python/bindings.hpp"
#include "tools/python/interrupt_progress.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace centrist::python {
namespace {

using core::SpatialPact;

py::array describe(const SpatialPact& pact, py::handle x) {
  const ImageBatch batch = image_batch(x);
  py::array_t<float> out = float_matrix(batch.images.size(), static_cast<std::size_t>(pact.dimension()));
  float* rows = out.mutable_data();
  {
    py::gil_scoped_release nogil;
    const core::RowMatrixF features = pact.describe_all(gray_images(batch.images));
    std::copy(features.data(), features.data() + features.size(), rows);
  }
  return squeeze_single(out, batch.single);
}

py::dict params_dict(const SpatialPact& p) {
  const core::PactParams& q = p.params();
  return py::dict("levels"_a = q.levels, "components"_a = q.components, "sobel"_a = q.sobel,
                  "block_stats"_a = q.block_stats);
}

}  // namespace

void bind_pact(py::module_& m) {
  const core::PactParams d;
  py::class_<SpatialPact> c(m, "SpatialPact",
                            "Spatial PACT (SPEC 3): per pyramid block, CENTRIST without bins 0 and 255 projected on "
                            "a PCA basis, plus the block's mean and deviation; 1302 values for the defaults.");
  bind_file_io(c, "Raises FileNotFoundError or ModelFileError naming the file.");
  c.def_static(
          "train",
          [](py::handle images, int levels, int components, bool sobel, bool block_stats) {
            core::PactParams p;
            p.levels = levels;
            p.components = components;
            p.sobel = sobel;
            p.block_stats = block_stats;
            const ImageBatch batch{array_images(images), false};
            InterruptProgress progress;
            py::gil_scoped_release nogil;
            return SpatialPact::train(gray_images(batch.images), p, progress);
          },
          "images"_a, "levels"_a = d.levels, "components"_a = d.components, "sobel"_a = d.sobel,
          "block_stats"_a = d.block_stats,
          "Fits the PCA basis on every block of every image given (the paper: the first 100 images of each class).")
      .def("describe", &describe, "images"_a,
           "Features (float32) of an image, or one row per image of a list (in parallel).")
      .def_property_readonly("dimension", &SpatialPact::dimension)
      .def_property_readonly("params", &params_dict)
      .def("__repr__", [](const SpatialPact& p) {
        return "<centrist.SpatialPact levels " + std::to_string(p.params().levels) + ", " +
               std::to_string(p.params().components) + " components" + (p.params().sobel ? ", Sobel" : "") + ", " +
               std::to_string(p.dimension()) + " values>";
      });
}

}  // namespace centrist::python
