// The centrist._centrist extension module; the package centrist/__init__.py
// re-exports it.
#include "centrist_version.hpp"
#include "tools/python/bindings.hpp"
#include "tools/python/errors.hpp"

PYBIND11_MODULE(_centrist, m) {
  m.doc() = "CENTRIST scene classification (Wu & Rehg): the C++ library from NumPy";
  m.attr("__version__") = CENTRIST_VERSION_STRING;
  centrist::python::register_errors(m);
  centrist::python::bind_core(m);
  centrist::python::bind_codebook(m);
  centrist::python::bind_pact(m);
  centrist::python::bind_model(m);
  centrist::python::bind_train(m);
}
