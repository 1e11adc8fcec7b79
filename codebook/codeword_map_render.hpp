// Colours for codeword maps (Wu & Rehg Fig. 16: "a random RGB tuple for
// each codeword index"): codeword k always gets the same colour, in every
// image, run and machine (derived from k with core/random.hpp), vivid
// enough to stand apart from the two neutral greys that mark pixels without
// a codeword.
//
//   cv::Mat1i words = CodewordMapper(codebook).map(gray);
//   cv::Mat3b bgr = render_codeword_map(words);
//   std::vector<CodewordShare> top = most_frequent_codewords(words, codebook.size(), 12);
//
// Cost: O(W H) per render, O(W H + K log K) for the frequencies.
#pragma once

#include <cstddef>
#include <vector>

#include <opencv2/core.hpp>

namespace centrist::codebook {

/// Colour (BGR) of codeword k >= 0: a hue, saturation in [0.55, 1] and value
/// in [0.6, 1] drawn from a stream seeded by k.
cv::Vec3b codeword_colour(int k);
/// Colour of kMapOutside pixels (the window leaves the census-transform image).
cv::Vec3b outside_colour();
/// Colour of kMapExcluded pixels (uniform windows the codebook leaves out).
cv::Vec3b excluded_colour();

/// BGR picture of a codeword map (codeword_map.hpp values).
cv::Mat3b render_codeword_map(const cv::Mat1i& words);

struct CodewordShare {
  int word = 0;
  std::size_t pixels = 0;
  double fraction = 0.0;  ///< of the pixels that have a codeword
};

/// The `top` most frequent codewords of a map, most frequent first (ties:
/// lower index first).
/// @throws std::invalid_argument for a map value >= K.
std::vector<CodewordShare> most_frequent_codewords(const cv::Mat1i& words, int K, std::size_t top);

}  // namespace centrist::codebook
