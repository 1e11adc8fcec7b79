// Fuzz target: arbitrary bytes as a model file. Anything but a clean
// ModelFileError (or a valid model) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "classifiers/pipeline/model.hpp"
#include "core/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const centrist::Model model = centrist::Model::from_bytes(bytes, "fuzz-input");
    (void)model.feature_dimension();
  } catch (const centrist::ModelFileError&) {
    // expected for damaged input
  }
  return 0;
}
