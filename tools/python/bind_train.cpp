// centrist.train(data_dir, **options), centrist.train_images(images, labels,
// ...), centrist.train_options(): the training pipeline with the options of
// `centrist train`, named as its flags (--words -> words, --bow-norm ->
// bow_norm, --C -> C) and parsed by the CLI's own tools::to_train_params, so
// that an option means exactly what the flag means and fails with its message.
#include <variant>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "classifiers/pipeline/train_model.hpp"
#include "core/dataset.hpp"
#include "tools/pipeline_options.hpp"
#include "tools/python/bindings.hpp"
#include "tools/python/interrupt_progress.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace centrist::python {
namespace {

using tools::PipelineOptions;

using Member = std::variant<std::string PipelineOptions::*, int PipelineOptions::*, double PipelineOptions::*,
                            bool PipelineOptions::*, std::uint64_t PipelineOptions::*,
                            std::vector<double> PipelineOptions::*>;

struct OptionField {
  const char* name;
  Member member;
  bool unset_by_default;  ///< the default means "the library's choice": shown as None
};

// Every flag of tools::add_pipeline_options, in its order.
const OptionField kFields[] = {
    {"encoder", &PipelineOptions::encoder, false},
    {"words", &PipelineOptions::words, false},
    {"kmeans_tolerance", &PipelineOptions::kmeans_tolerance, true},
    {"kernel", &PipelineOptions::kernel, false},
    {"sample", &PipelineOptions::sample, false},
    {"patch", &PipelineOptions::patch, false},
    {"step", &PipelineOptions::step, false},
    {"patch_norm", &PipelineOptions::patch_norm, true},
    {"patch_scale", &PipelineOptions::patch_scale, true},
    {"min_variance", &PipelineOptions::min_variance, true},
    {"levels", &PipelineOptions::levels, false},
    {"bow_norm", &PipelineOptions::bow_norm, true},
    {"level_weights", &PipelineOptions::level_weights, true},
    {"assign", &PipelineOptions::assign, false},
    {"sobel", &PipelineOptions::sobel, false},
    {"mirror", &PipelineOptions::mirror, false},
    {"components", &PipelineOptions::components, false},
    {"classifier", &PipelineOptions::classifier, true},
    {"C", &PipelineOptions::C, true},
    {"cv_folds", &PipelineOptions::cv_folds, false},
    {"gamma", &PipelineOptions::gamma, true},
    {"svm_probability", &PipelineOptions::svm_probability, true},
    {"image_size", &PipelineOptions::image_size, false},
    {"seed", &PipelineOptions::seed, false},
    {"augment_scales", &PipelineOptions::augment_scales, true},  // train's --augment-scales
};

// Python and NumPy scalars (GridSearchCV grids are often NumPy arrays).
bool is_boolean(py::handle v) {
  return py::isinstance<py::bool_>(v) || py::type::handle_of(v).attr("__name__").cast<std::string>() == "bool_";
}
bool is_integer(py::handle v) { return !is_boolean(v) && !PyFloat_Check(v.ptr()) && PyIndex_Check(v.ptr()); }
bool is_number(py::handle v) { return is_integer(v) || PyFloat_Check(v.ptr()); }

// The text a flag would be given: C takes a number or "auto",
// svm_probability True / False or "on" / "off", image_size a side in pixels
// or "auto" / "native".
std::string flag_text(const OptionField& f, py::handle value) {
  const std::string_view name = f.name;
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (name == "svm_probability" && is_boolean(value)) return value.cast<bool>() ? "on" : "off";
  if (name == "C" && is_number(value)) return py::repr(py::float_(py::reinterpret_borrow<py::object>(value))).cast<std::string>();
  if (name == "image_size" && is_integer(value)) return std::to_string(value.cast<long long>());
  const char* expected = name == "C"                 ? "a number or 'auto'"
                         : name == "svm_probability" ? "a bool, 'on' or 'off'"
                         : name == "image_size"      ? "a side in pixels, 'auto' or 'native'"
                                                     : "a string";
  throw py::type_error("option " + std::string(name) + ": expected " + expected + ", got " +
                       py::repr(value).cast<std::string>());
}

void set_field(PipelineOptions& o, const OptionField& f, py::handle value) {
  std::visit(
      [&](auto member) {
        using T = std::remove_reference_t<decltype(o.*member)>;
        if constexpr (std::is_same_v<T, std::string>) {
          o.*member = flag_text(f, value);
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          // A sequence of numbers (list, tuple, NumPy array), as the flag's comma-separated list.
          const bool sequence = py::isinstance<py::sequence>(value) && !py::isinstance<py::str>(value);
          bool numbers = sequence || py::hasattr(value, "__array__");
          std::vector<double> factors;
          if (numbers) {
            for (py::handle item : py::iter(value)) {
              if (!is_number(item)) numbers = false;
              else factors.push_back(item.cast<double>());
            }
          }
          if (!numbers)
            throw py::type_error("option " + std::string(f.name) + ": expected a sequence of numbers, got " +
                                 py::repr(value).cast<std::string>());
          o.*member = std::move(factors);
        } else {
          const bool ok = std::is_same_v<T, bool> ? is_boolean(value)
                          : std::is_floating_point_v<T> ? is_number(value)
                                                        : is_integer(value);
          if (!ok) {
            const char* expected = std::is_same_v<T, bool> ? "a bool" : std::is_floating_point_v<T> ? "a number" : "an int";
            throw py::type_error("option " + std::string(f.name) + ": expected " + expected + ", got " +
                                 py::repr(value).cast<std::string>());
          }
          o.*member = value.cast<T>();
        }
      },
      f.member);
}

PipelineOptions options_from(const py::kwargs& kwargs) {
  PipelineOptions o;
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    const auto* f = std::find_if(std::begin(kFields), std::end(kFields), [&](const OptionField& x) { return name == x.name; });
    if (f == std::end(kFields)) {
      std::string known;
      for (const OptionField& x : kFields) known += std::string(known.empty() ? "" : ", ") + x.name;
      throw py::type_error("unexpected option '" + name + "' (options: " + known + ")");
    }
    if (!value.is_none()) set_field(o, *f, value);
  }
  return o;
}

py::dict default_options() {
  const PipelineOptions o;
  py::dict d;
  for (const OptionField& f : kFields) {
    d[f.name] = f.unset_by_default ? py::none() : std::visit([&](auto member) { return py::cast(o.*member); }, f.member);
  }
  return d;
}

pipeline::Model train_dir(const std::filesystem::path& root, std::size_t train_per_class, const py::kwargs& kwargs) {
  const pipeline::TrainParams params = tools::to_train_params(options_from(kwargs));
  InterruptProgress progress;
  std::vector<std::string> failures;
  pipeline::Model model;
  {
    py::gil_scoped_release nogil;
    const core::Dataset data = core::scan_dataset(root);
    if (data.class_names.size() < 2) {
      throw InputError(root, "only one class folder ('" + data.class_names[0] + "'): a classifier needs at least two");
    }
    std::vector<std::size_t> train;
    if (train_per_class > 0) {
      train = core::random_split(data, train_per_class, params.seed).train;  // as `centrist train --train-per-class`
    } else {
      for (std::size_t i = 0; i < data.images.size(); ++i) train.push_back(i);
    }
    const core::WorkingResolution resolution = pipeline::training_resolution(params, data, train);
    pipeline::LoadOptions load = pipeline::load_options_for(params, resolution);
    if (train_per_class > 0) load.view_images = train;  // the others are not used
    const pipeline::LoadedImages images = pipeline::load_images(data, load, params.codebook.sample.dense, progress);
    failures = images.failures;
    pipeline::ModelProvenance provenance;
    provenance.data_path = std::filesystem::absolute(root).string();
    provenance.train_per_class = train_per_class;
    model = pipeline::train_model(images, train, params, provenance, progress);
  }
  for (const std::string& f : failures) warn_skipped(f);
  return model;
}

// params.resolution for images in memory: automatic, the median of their sizes
// (pipeline::training_resolution's rule for files).
core::WorkingResolution resolution_of(const pipeline::TrainParams& params, const std::vector<cv::Mat>& images) {
  if (!params.resolution.automatic || images.empty()) return params.resolution.fixed;
  std::vector<cv::Size> sizes;
  for (const cv::Mat& m : images) sizes.push_back(m.size());
  return core::WorkingResolution::median_of(sizes);
}

pipeline::Model train_images(py::handle images, const std::vector<int>& labels,
                             std::optional<std::vector<std::string>> class_names, const py::kwargs& kwargs) {
  const pipeline::TrainParams params = tools::to_train_params(options_from(kwargs));
  const ImageBatch batch{array_images(images), false};
  std::vector<std::string> names;
  if (class_names) {
    names = *class_names;
  } else {
    const int classes = labels.empty() ? 0 : *std::max_element(labels.begin(), labels.end()) + 1;
    for (int c = 0; c < classes; ++c) names.push_back(std::to_string(c));
  }
  if (names.size() < 2) throw py::value_error("train_images: a classifier needs at least two classes, got " + std::to_string(names.size()));
  InterruptProgress progress;
  py::gil_scoped_release nogil;
  const std::vector<cv::Mat> inputs = library_inputs(batch.images);
  const pipeline::LoadedImages loaded =
      pipeline::load_images(inputs, labels, names, pipeline::load_options_for(params, resolution_of(params, inputs)),
                            params.codebook.sample.dense, progress);
  if (!loaded.failures.empty()) throw std::invalid_argument(loaded.failures.front());
  std::vector<std::size_t> all(inputs.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return pipeline::train_model(loaded, all, params, {}, progress);
}

}  // namespace

void bind_train(py::module_& m) {
  m.def("train", &train_dir, "data_dir"_a, "train_per_class"_a = 0,
        "Trains a model on a dataset folder (one sub-folder of images per class), as `centrist train`: options "
        "are its flags (words=200, kernel='hik', encoder='pact', C='auto', ...; see train_options()). "
        "train_per_class > 0 trains on that many random images per class (seed=...). Unreadable images are "
        "skipped with a UserWarning naming them.");
  m.def("train_images", &train_images, "images"_a, "labels"_a, "class_names"_a = py::none(),
        "Trains a model on decoded images and their labels (ints 0..C-1; class_names[c] names label c, "
        "default '0', '1', ...), with the options of train(). Raises ValueError for an unusable image.");
  m.def("train_options", &default_options,
        "The options of train() and train_images() with their defaults (None: the library's default).");
  m.def(
      "_has_probability",
      [](const py::kwargs& kwargs) {
        const pipeline::TrainParams params = tools::to_train_params(options_from(kwargs));
        const auto cp = params.classifier_params();
        const auto* svm = std::get_if<classifiers::KernelSvmParams>(&cp);
        return svm != nullptr && svm->probability;
      },
      "Whether a model trained with these options has probability output.");
}

}  // namespace centrist::python
