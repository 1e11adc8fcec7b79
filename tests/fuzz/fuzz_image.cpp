// Fuzz target: arbitrary bytes through image decoding and the descriptors a
// user's image goes through. Any outcome but a clean InputError is a bug.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/census_transform.hpp"
#include "core/centrist.hpp"
#include "core/dense_grid.hpp"
#include "core/errors.hpp"
#include "core/image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<unsigned char> bytes(data, data + size);
  try {
    const cv::Mat1b gray = centrist::core::decode_gray(bytes, "fuzz-input");
    // Bound the work per input: decoders may legitimately produce huge images.
    if (gray.total() > (1u << 22)) return 0;
    const auto d = centrist::core::dense_centrist(gray);
    const auto sobel = centrist::core::sobel_magnitude(gray);
    (void)centrist::core::dense_centrist(sobel);
    (void)d;
  } catch (const centrist::InputError&) {
    // expected for malformed input
  }
  return 0;
}
