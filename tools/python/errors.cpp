#include "tools/python/errors.hpp"

#include <filesystem>
#include <string_view>

#include "core/errors.hpp"

namespace py = pybind11;

namespace centrist::python {
namespace {

// Module-lifetime references (never destroyed: the interpreter may be
// finalising when static destructors run).
PyObject* input_error = nullptr;
PyObject* model_file_error = nullptr;

bool ends_with(std::string_view s, std::string_view tail) {
  return s.size() >= tail.size() && s.substr(s.size() - tail.size()) == tail;
}

// The libraries' wording for a path that does not exist.
bool names_missing_file(const std::filesystem::path& file, std::string_view message) {
  std::error_code ec;
  return (ends_with(message, ": no such file") || ends_with(message, ": dataset folder does not exist")) &&
         !std::filesystem::exists(file, ec);
}

// OSError's `filename` is left unset: setting it would make str() the
// "[Errno ...]" form instead of the library's message.
template <class E>
void raise_file_error(const E& e, PyObject* type) {
  PyErr_SetString(names_missing_file(e.file(), e.what()) ? PyExc_FileNotFoundError : type, e.what());
}

}  // namespace

void register_errors(py::module_& m) {
  py::object bases = py::make_tuple(py::handle(PyExc_OSError), py::handle(PyExc_ValueError));
  input_error = PyErr_NewExceptionWithDoc(
      "centrist.InputError", "An image (file or array) or a dataset folder that cannot be used.", bases.ptr(), nullptr);
  model_file_error = PyErr_NewExceptionWithDoc(
      "centrist.ModelFileError",
      "A model or codebook file (or bytes) that is truncated, corrupt, of another kind or version, or inconsistent.",
      bases.ptr(), nullptr);
  if (input_error == nullptr || model_file_error == nullptr) throw py::error_already_set();
  m.add_object("InputError", py::handle(input_error));
  m.add_object("ModelFileError", py::handle(model_file_error));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      raise_file_error(e, input_error);
    } catch (const ModelFileError& e) {
      raise_file_error(e, model_file_error);
    } catch (const ResourceError& e) {
      PyErr_SetString(PyExc_MemoryError, e.what());
    } catch (const Cancelled& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });
}

}  // namespace centrist::python
