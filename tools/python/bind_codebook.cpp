// centrist.Codebook (train / load / save / assign) and centrist.BowEncoder
// (encode), keyword names as the `centrist codebook` / `train` flags.
#include <tbb/parallel_for.h>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "codebook/bow_encoder.hpp"
#include "codebook/train_codebook.hpp"
#include "tools/python/bindings.hpp"
#include "tools/python/interrupt_progress.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace centrist::python {
namespace {

using codebook::BowEncoder;
using codebook::Codebook;

bool is_path(py::handle h) { return py::isinstance<py::str>(h) || py::hasattr(h, "__fspath__"); }

Codebook train_codebook(py::handle images, const codebook::CodebookTrainingParams& params) {
  InterruptProgress progress;
  const py::list items = py::reinterpret_borrow<py::object>(images);
  if (items.size() > 0 && is_path(items[0])) {
    const auto files = items.cast<std::vector<std::filesystem::path>>();
    py::gil_scoped_release nogil;
    return codebook::train_codebook(files, params, progress).codebook;
  }
  const ImageBatch batch{array_images(items), false};
  py::gil_scoped_release nogil;
  return codebook::train_codebook(gray_images(batch.images), params, progress).codebook;
}

// Dense descriptors of `x` (a DenseDescriptors, or an image described on `grid`).
core::DenseDescriptors descriptors_of(py::handle x, const core::DenseParams& grid) {
  if (py::isinstance<core::DenseDescriptors>(x)) return x.cast<core::DenseDescriptors>();
  const GrayView g = gray_view(x);
  py::gil_scoped_release nogil;
  return core::dense_centrist(g.gray, grid);
}

py::array encode(const BowEncoder& encoder, py::handle x) {
  if (py::isinstance<core::DenseDescriptors>(x)) {
    const auto& d = x.cast<const core::DenseDescriptors&>();
    std::vector<float> v;
    {
      py::gil_scoped_release nogil;
      v = encoder.encode(d);
    }
    return py::array_t<float>(static_cast<py::ssize_t>(v.size()), v.data());
  }
  return rows_per_image(
      x, encoder.dimension(), [](const ImageBatch& batch) { return gray_images(batch.images); },
      [&](const cv::Mat1b& gray) { return encoder.encode_image(gray); });
}

py::dict training_info(const Codebook& c) {
  const codebook::TrainingInfo& t = c.training_info();
  return py::dict("seed"_a = t.seed, "patches"_a = t.patches, "iterations"_a = t.iterations,
                  "objective"_a = t.objective, "converged"_a = t.converged);
}

void bind_codebook_class(py::module_& m) {
  const codebook::CodebookTrainingParams d;
  py::class_<Codebook> c(m, "Codebook",
                         "Visual-word codebook: k-means (Euclidean or HIK) on dense CENTRIST patches (SPEC 4).");
  bind_file_io(c, "Raises FileNotFoundError or ModelFileError naming the file.");
  c.def_static(
          "train",
          [](py::handle images, int words, const std::string& kernel, double sample, std::uint64_t seed,
             const std::string& normalization, int scale, float min_variance, int patch, int step,
             int max_iterations, double tolerance) {
            codebook::CodebookTrainingParams p;
            p.kmeans.k = words;
            p.kmeans.kernel = codebook::codebook_kernel_from_string(kernel);
            p.kmeans.seed = seed;
            p.kmeans.max_iterations = max_iterations;
            p.kmeans.tolerance = tolerance;
            p.sample.fraction = sample;
            p.sample.seed = seed;  // as `centrist codebook --seed`
            p.sample.patch.normalization = codebook::patch_normalization_from_string(normalization);
            p.sample.patch.scale = scale;
            p.sample.patch.min_variance = min_variance;
            p.sample.dense = core::DenseParams{patch, step};
            return train_codebook(images, p);
          },
          "images"_a, "words"_a = d.kmeans.k, "kernel"_a = codebook::to_string(d.kmeans.kernel),
          "sample"_a = d.sample.fraction, "seed"_a = d.kmeans.seed,
          "normalization"_a = codebook::to_string(d.sample.patch.normalization), "scale"_a = d.sample.patch.scale,
          "min_variance"_a = d.sample.patch.min_variance, "patch"_a = d.sample.dense.patch_size,
          "step"_a = d.sample.dense.step, "max_iterations"_a = d.kmeans.max_iterations,
          "tolerance"_a = d.kmeans.tolerance,
          "k-means on a `sample` fraction of each image's patches, as `centrist codebook`. `images`: NumPy "
          "images or image files (paths).")
      .def(
          "assign",
          [](const Codebook& c, py::handle x, const std::string& method) {
            codebook::AssignOptions options;
            options.method = codebook::assign_method_from_string(method);
            const core::DenseDescriptors d = descriptors_of(x, c.dense_params());
            std::vector<int> words;
            {
              py::gil_scoped_release nogil;
              c.assign(d, words, options);
            }
            return py::array_t<int>(static_cast<py::ssize_t>(words.size()), words.data());
          },
          "descriptors"_a, "method"_a = "exact",
          "Nearest codeword of every patch (int32, -1: patch left out) of a DenseDescriptors or of an image "
          "(described on the codebook's grid); method: exact or flann.")
      .def("__len__", &Codebook::size)
      .def_property_readonly("words", &Codebook::size)
      .def_property_readonly("kernel", [](const Codebook& c) { return codebook::to_string(c.kernel()); })
      .def_property_readonly("patch_size", [](const Codebook& c) { return c.dense_params().patch_size; })
      .def_property_readonly("step", [](const Codebook& c) { return c.dense_params().step; })
      .def_property_readonly("normalization", [](const Codebook& c) { return codebook::to_string(c.patch_params().normalization); })
      .def_property_readonly("centres",
                             [](py::object self) {
                               const auto& c = self.cast<const Codebook&>();
                               return py::array_t<float>({c.size(), Codebook::dims()}, c.centres().data(), self);
                             },
                             "K x 256 float32 codeword centres in preprocessed units (a view)")
      .def_property_readonly("training_info", &training_info)
      .def("__repr__", [](const Codebook& c) {
        return "<centrist.Codebook " + std::to_string(c.size()) + " words, " + codebook::to_string(c.kernel()) + ">";
      });
}

}  // namespace

void bind_codebook(py::module_& m) {
  bind_codebook_class(m);
  const codebook::BowParams bow;
  py::class_<BowEncoder>(m, "BowEncoder",
                         "Bag of visual words on a spatial pyramid: K x 31 values for levels = 2 (SPEC 4).")
      .def(py::init([](const Codebook& c, int levels, const std::string& bow_norm, const std::string& level_weights,
                       const std::string& assign) {
             codebook::BowParams p;
             p.levels = levels;
             p.normalization = codebook::bow_normalization_from_string(bow_norm);
             p.weighting = codebook::level_weighting_from_string(level_weights);
             codebook::AssignOptions options;
             options.method = codebook::assign_method_from_string(assign);
             return BowEncoder(c, p, options);
           }),
           "codebook"_a, "levels"_a = bow.levels, "bow_norm"_a = codebook::to_string(bow.normalization),
           "level_weights"_a = codebook::to_string(bow.weighting), "assign"_a = "exact")
      .def("encode", &encode, "x"_a,
           "The pyramid vector (float32, dimension values) of a DenseDescriptors or an image; of a list of "
           "images, one row per image (computed in parallel).")
      .def_property_readonly("dimension", &BowEncoder::dimension)
      .def_property_readonly("words", &BowEncoder::words)
      .def_property_readonly("levels", [](const BowEncoder& e) { return e.params().levels; })
      .def_property_readonly("codebook", [](const BowEncoder& e) { return e.codebook(); })
      .def("__repr__", [](const BowEncoder& e) {
        return "<centrist.BowEncoder " + std::to_string(e.words()) + " words, levels " +
               std::to_string(e.params().levels) + ", " + std::to_string(e.dimension()) + " values>";
      });
}

}  // namespace centrist::python
