// centrist.Codebook (train / load / save / assign) and centrist.BowEncoder
// (encode), keyword names as the `centrist codebook` / `train` flags.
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

Codebook train_codebook(py::handle images, const codebook::CodebookTrainingParams& params,
                        const std::string& image_size) {
  const core::ResolutionChoice resolution = core::ResolutionChoice::parse(image_size);
  InterruptProgress progress;
  const py::list items = py::reinterpret_borrow<py::object>(images);
  if (items.size() > 0 && is_path(items[0])) {
    // As `centrist codebook`: unreadable files are skipped, with a warning.
    const auto files = items.cast<std::vector<std::filesystem::path>>();
    std::vector<core::ImageFailure> failures;
    Codebook c;
    {
      py::gil_scoped_release nogil;
      c = codebook::train_codebook(files, params, resolution, progress, &failures).codebook;
    }
    for (const auto& f : failures) warn_skipped(f.message);
    return c;
  }
  const ImageBatch batch{array_images(items), false};
  py::gil_scoped_release nogil;
  return codebook::train_codebook(library_inputs(batch.images), params, resolution, progress).codebook;
}

// An image as the codebook's own images were read: gray, at its working resolution.
cv::Mat1b prepared(const Codebook& c, const cv::Mat& input) {
  return core::prepare_image(input, core::ImageParams{c.resolution(), core::min_image_side(c.dense_params())},
                             "image");
}

// Dense descriptors of `x`: a DenseDescriptors as it is, an image prepared for the codebook.
core::DenseDescriptors descriptors_of(py::handle x, const Codebook& c) {
  if (py::isinstance<core::DenseDescriptors>(x)) return x.cast<core::DenseDescriptors>();
  const ArrayImage a = array_image(x, "image");
  py::gil_scoped_release nogil;
  return core::dense_centrist(prepared(c, model_input(a.mat)), c.dense_params());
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
      x, encoder.dimension(), [](const ImageBatch& batch) { return library_inputs(batch.images); },
      [&](const cv::Mat& image) { return encoder.encode_image(prepared(encoder.codebook(), image)); });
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
             int max_iterations, double tolerance, const std::string& image_size) {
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
            return train_codebook(images, p, image_size);
          },
          "images"_a, "words"_a = d.kmeans.k, "kernel"_a = codebook::to_string(d.kmeans.kernel),
          "sample"_a = d.sample.fraction, "seed"_a = d.kmeans.seed,
          "normalization"_a = codebook::to_string(d.sample.patch.normalization), "scale"_a = d.sample.patch.scale,
          "min_variance"_a = d.sample.patch.min_variance, "patch"_a = d.sample.dense.patch_size,
          "step"_a = d.sample.dense.step, "max_iterations"_a = d.kmeans.max_iterations,
          "tolerance"_a = d.kmeans.tolerance, "image_size"_a = "auto",
          "k-means on a `sample` fraction of each image's patches, as `centrist codebook`. `images`: NumPy "
          "images or image files (paths; unreadable ones are skipped with a UserWarning). image_size: the "
          "working resolution, 'auto' (the images' median), 'native' or a side in pixels.")
      .def(
          "assign",
          [](const Codebook& c, py::handle x, const std::string& method) {
            codebook::AssignOptions options;
            options.method = codebook::assign_method_from_string(method);
            const core::DenseDescriptors d = descriptors_of(x, c);
            std::vector<int> words;
            {
              py::gil_scoped_release nogil;
              c.assign(d, words, options);
            }
            return py::array_t<int>(static_cast<py::ssize_t>(words.size()), words.data());
          },
          "descriptors"_a, "method"_a = "exact",
          "Nearest codeword of every patch (int32, -1: patch left out) of a DenseDescriptors or of an image "
          "(brought to the codebook's working resolution and described on its grid); method: exact or flann.")
      .def("__len__", &Codebook::size)
      .def_property_readonly("words", &Codebook::size)
      .def_property_readonly("kernel", [](const Codebook& c) { return codebook::to_string(c.kernel()); })
      .def_property_readonly("patch_size", [](const Codebook& c) { return c.dense_params().patch_size; })
      .def_property_readonly("step", [](const Codebook& c) { return c.dense_params().step; })
      .def_property_readonly("resolution", [](const Codebook& c) { return c.resolution().side; },
                             "working resolution: sqrt(width x height) of the images it describes (0: native)")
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
           "The pyramid vector (float32, dimension values) of a DenseDescriptors or an image (at the codebook's "
           "working resolution); of a list of images, one row per image (computed in parallel).")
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
