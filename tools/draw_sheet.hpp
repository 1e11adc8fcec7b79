// Side-by-side picture sheets for `centrist visualize`: titled panels in a
// row (input | census transform | codeword map), a heading, and a legend of
// colour swatches, drawn with OpenCV on a white page so that a person reads
// them at a glance. Small images are enlarged by an integer factor (nearest
// neighbour: every pixel stays a crisp square) so that titles fit.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace centrist::tools {

struct SheetPanel {
  std::string title;
  cv::Mat3b image;  ///< all panels of a sheet have the same size
};

struct LegendEntry {
  cv::Vec3b colour;
  std::string label;
};

/// @param heading   one line above the panels (file name, codebook)
/// @param legend    swatches laid out in up to 4 columns under the panels, in order down each column
/// @param min_side  panels are enlarged until their shorter side is at least this
/// @throws std::invalid_argument for no panel or panels of different sizes.
cv::Mat3b draw_sheet(const std::string& heading, const std::vector<SheetPanel>& panels,
                     const std::string& legend_title, const std::vector<LegendEntry>& legend, int min_side = 192);

/// Encodes `image` as PNG in memory and writes it atomically.
/// @throws InputError naming the file when it cannot be written.
void write_png(const std::filesystem::path& file, const cv::Mat& image);

}  // namespace centrist::tools
