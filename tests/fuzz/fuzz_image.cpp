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
#include "core/image_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<unsigned char> bytes(data, data + size);
  try {
    const cv::Mat1b decoded = centrist::core::decode_gray(bytes, "fuzz-input");
    // Bound the work per input: decoders may legitimately produce huge images.
    if (decoded.total() > (1u << 22)) return 0;
    // As every command reads an image: the size checks and a working
    // resolution (images too small for one patch are an InputError there).
    const centrist::core::ImageParams params{centrist::core::WorkingResolution{256},
                                             centrist::core::min_image_side(centrist::core::DenseParams{})};
    const cv::Mat1b gray = centrist::core::prepare_image(decoded, params, "fuzz-input");
    const auto d = centrist::core::dense_centrist(gray);
    const auto sobel = centrist::core::sobel_magnitude(gray);
    (void)centrist::core::dense_centrist(sobel);
    (void)d;
  } catch (const centrist::InputError&) {
    // expected for malformed input
  }
  return 0;
}
