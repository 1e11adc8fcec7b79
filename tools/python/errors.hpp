// C++ exceptions as Python exceptions, with the messages the CLI prints
// after "centrist: error: ":
//
//   InputError (image file or array,    -> centrist.InputError
//     dataset folder)
//   ModelFileError (model, codebook)    -> centrist.ModelFileError
//   (both an OSError and a ValueError, as io.UnsupportedOperation: a bad
//   file is caught as OSError, a bad array as ValueError)
//   either, for a file that does not exist -> FileNotFoundError
//   ResourceError (memory limit)        -> MemoryError
//   Cancelled (Ctrl-C in a long call)   -> KeyboardInterrupt
//   std::invalid_argument               -> ValueError (pybind11's own rule)
#pragma once

#include <pybind11/pybind11.h>

namespace centrist::python {

/// Creates centrist.InputError and centrist.ModelFileError in `m` and
/// registers the translations above.
void register_errors(pybind11::module_& m);

}  // namespace centrist::python
