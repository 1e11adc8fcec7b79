// centrist.Model: the deployable model (pipeline::Model's public API):
// load / from_bytes / save / to_bytes / pickle, predict, predict_labels,
// decision_function, predict_proba (models with probability output only),
// features.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "classifiers/pipeline/model.hpp"
#include "core/errors.hpp"
#include "tools/python/bindings.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace centrist::python {
namespace {

using pipeline::Model;
using pipeline::Prediction;

bool has_probability(const Model& model) {
  const auto* svm = model.classifier().get_if<classifiers::KernelSvm>();
  return svm != nullptr && svm->params().probability;
}

// The images prepared as Model::predict prepares them (core::prepare_image
// with the model's image_params(): gray, working resolution, size checks),
// here so that an error names the image by its index; the model's own
// preparation of them is then a no-op.
std::vector<cv::Mat> model_inputs(const Model& model, const ImageBatch& batch) {
  const core::ImageParams params = model.image_params();
  const auto name = [&](std::size_t i) { return batch.single ? std::string("image") : "images[" + std::to_string(i) + "]"; };
  std::vector<cv::Mat> inputs = library_inputs(batch.images);
  const std::vector<core::ImageFailure> failed = core::for_each_input(
      inputs.size(), "preparing images", [&](std::size_t i) { inputs[i] = core::prepare_image(inputs[i], params, name(i)); });
  if (!failed.empty()) throw InputError(name(failed.front().index), failed.front().problem);
  return inputs;
}

struct Predicted {
  ImageBatch batch;
  std::vector<Prediction> predictions;
};

Predicted predict_all(const Model& model, py::handle images) {
  Predicted p{image_batch(images), {}};
  py::gil_scoped_release nogil;
  p.predictions = model.predict(model_inputs(model, p.batch));
  return p;
}

py::object class_names_of(const Model& model, py::handle images) {
  const Predicted p = predict_all(model, images);
  if (p.batch.single) return py::str(p.predictions.front().class_name);
  py::list names;
  for (const Prediction& q : p.predictions) names.append(q.class_name);
  return names;
}

py::object labels_of(const Model& model, py::handle images) {
  const Predicted p = predict_all(model, images);
  if (p.batch.single) return py::int_(p.predictions.front().label);
  py::array_t<int> labels(static_cast<py::ssize_t>(p.predictions.size()));
  for (std::size_t i = 0; i < p.predictions.size(); ++i) labels.mutable_at(i) = p.predictions[i].label;
  return labels;
}

// The Prediction scores, one row per image: decision values or votes, or
// the class probabilities of a model with probability output.
py::array scores_of(const Model& model, py::handle images) {
  const Predicted p = predict_all(model, images);
  const auto classes = static_cast<std::size_t>(model.num_classes());
  py::array_t<float> out = float_matrix(p.predictions.size(), classes);
  float* rows = out.mutable_data();
  for (std::size_t i = 0; i < p.predictions.size(); ++i) {
    std::copy(p.predictions[i].scores.begin(), p.predictions[i].scores.end(), rows + i * classes);
  }
  return squeeze_single(out, p.batch.single);
}

py::array features_of(const Model& model, py::handle images) {
  return rows_per_image(
      images, model.feature_dimension(), [&](const ImageBatch& batch) { return model_inputs(model, batch); },
      [&](const cv::Mat& image) { return model.features(image); });
}

py::dict provenance_of(const Model& model) {
  const pipeline::ModelProvenance& p = model.provenance();
  return py::dict("data_path"_a = p.data_path, "training_images"_a = p.training_images,
                  "skipped_images"_a = p.skipped_images, "train_per_class"_a = p.train_per_class, "seed"_a = p.seed,
                  "library_version"_a = p.library_version, "created"_a = p.created,
                  "training_accuracy"_a = p.training_accuracy, "mirror_training"_a = p.mirror_training,
                  "image_size"_a = p.image_size, "augment_scales"_a = p.augment_scales,
                  "stage_seconds"_a = p.stage_seconds);
}

std::string repr_of(const Model& model) {
  return "<centrist.Model " + to_string(model.encoder()) + ", " + to_string(model.classifier().kind()) + ", " +
         std::to_string(model.num_classes()) + " classes, " + std::to_string(model.feature_dimension()) +
         " features" + (has_probability(model) ? ", probability output" : "") + ">";
}

void bind_persistence(py::class_<Model>& c) {
  bind_file_io(c, "Raises FileNotFoundError, or ModelFileError (an OSError and a ValueError) naming the file.");
  c.def_static(
          "from_bytes",
          [](const py::bytes& data, const std::filesystem::path& name) {
            std::string bytes = data;
            py::gil_scoped_release nogil;
            return Model::from_bytes(bytes, name);
          },
          "data"_a, "name"_a = "<bytes>", "The model of the bytes of a model file (to_bytes); `name` is used in errors.")
      .def(
          "to_bytes",
          [](const Model& m, const std::string& archive) {
            const core::ArchiveFormat format = core::archive_format_from_string(archive);
            std::string bytes;
            {
              py::gil_scoped_release nogil;
              bytes = m.to_bytes(format);
            }
            return py::bytes(bytes);
          },
          "archive"_a = "binary", "The bytes save() writes.")
      .def(py::pickle([](const Model& m) { return py::make_tuple(py::bytes(m.to_bytes())); },
                      [](const py::tuple& state) {
                        if (state.size() != 1) throw py::value_error("Model: bad pickle state");
                        return Model::from_bytes(state[0].cast<std::string>(), "<pickle>");
                      }));
}

}  // namespace

void bind_model(py::module_& m) {
  py::class_<Model> c(m, "Model",
                      "A trained model (encoder + classifier + class names), as `centrist train` writes it. "
                      "Images: H x W or H x W x C (RGB/RGBA) arrays of uint8, uint16 or float in [0, 1]; "
                      "a list of them (or a stacked array) for many.");
  bind_persistence(c);
  c.def("predict", &class_names_of, "images"_a,
        "Class name of an image (str), or of each image of a list (list of str), in parallel.")
      .def("predict_labels", &labels_of, "images"_a, "Index into class_names of the predicted class (int32).")
      .def("decision_function", &scores_of, "images"_a,
           "The class scores (float32, one row per image; larger: more likely): SVM decision values or votes, "
           "or the class probabilities of a model with probability output. predict is their arg max.")
      .def_property_readonly(
          "predict_proba",
          [](py::object self) -> py::object {
            if (!has_probability(self.cast<const Model&>())) {
              throw py::attribute_error(
                  "predict_proba: this model has no probability output (train with encoder='pact' and its default "
                  "kernel SVM, or svm_probability='on')");
            }
            return self.attr("decision_function");
          },
          "Class probabilities (float32, rows sum to 1) for a model with probability output (has_probability).")
      .def("features", &features_of, "images"_a, "The encoder's feature vectors (float32, feature_dimension each).")
      .def_property_readonly("class_names", &Model::class_names)
      .def_property_readonly("num_classes", &Model::num_classes)
      .def_property_readonly("encoder", [](const Model& x) { return to_string(x.encoder()); })
      .def_property_readonly("classifier", [](const Model& x) { return to_string(x.classifier().kind()); })
      .def_property_readonly("feature_dimension", &Model::feature_dimension)
      .def_property_readonly("min_image_side", &Model::min_image_side)
      .def_property_readonly("resolution", [](const Model& x) { return x.resolution().side; },
                             "working resolution: every image is resized to sqrt(width x height) = this (0: native)")
      .def_property_readonly("has_probability", &has_probability)
      .def_property_readonly("provenance", &provenance_of)
      .def_property_readonly("bow",
                             [](const Model& x) -> std::optional<codebook::BowEncoder> {
                               if (x.bow() == nullptr) return std::nullopt;
                               return *x.bow();
                             })
      .def_property_readonly("pact",
                             [](const Model& x) -> std::optional<core::SpatialPact> {
                               if (x.pact() == nullptr) return std::nullopt;
                               return *x.pact();
                             })
      .def("__repr__", &repr_of);
}

}  // namespace centrist::python
