#include "tools/draw_sheet.hpp"

#include <algorithm>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/atomic_file.hpp"
#include "core/errors.hpp"

namespace centrist::tools {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr int kMargin = 16;
constexpr int kGap = 16;
const cv::Scalar kInk(20, 20, 20);
const cv::Scalar kFrame(170, 170, 170);

int text_width(const std::string& text, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, thickness, &baseline).width;
}

// Largest scale <= `scale` at which `text` fits in `width` pixels.
double fitting_scale(const std::string& text, double scale, int width) {
  while (scale > 0.3 && text_width(text, scale) > width) scale *= 0.9;
  return scale;
}

}  // namespace

cv::Mat3b draw_sheet(const std::string& heading, const std::vector<SheetPanel>& panels, const std::string& legend_title,
                     const std::vector<LegendEntry>& legend, int min_side) {
  if (panels.empty()) throw std::invalid_argument("draw_sheet: no panel");
  const cv::Size size = panels.front().image.size();
  for (const auto& p : panels) {
    if (p.image.size() != size || p.image.empty()) throw std::invalid_argument("draw_sheet: panels differ in size");
  }
  const int factor = std::clamp((min_side + std::min(size.width, size.height) - 1) / std::min(size.width, size.height), 1, 8);
  const cv::Size panel(size.width * factor, size.height * factor);
  const int n = static_cast<int>(panels.size());

  const double heading_scale = 0.6, title_scale = 0.5, legend_scale = 0.45;
  const int heading_h = 36, title_h = 26, legend_row_h = 22, swatch = 14;
  int width = 2 * kMargin + n * panel.width + (n - 1) * kGap;
  width = std::max(width, 2 * kMargin + text_width(heading, heading_scale, 1));
  int column_w = 0;
  for (const auto& e : legend) column_w = std::max(column_w, swatch + 8 + text_width(e.label, legend_scale) + 24);
  // At most 4 columns, filled top to bottom so that the list reads in order.
  const int columns = legend.empty() ? 1 : std::clamp((width - 2 * kMargin) / std::max(1, column_w), 1, 4);
  const int legend_rows = legend.empty() ? 0 : (static_cast<int>(legend.size()) + columns - 1) / columns;
  const int legend_top = heading_h + title_h + panel.height + kGap;
  const int height = legend_top + (legend.empty() ? 0 : 24 + legend_rows * legend_row_h) + kMargin;

  cv::Mat3b page(height, width, cv::Vec3b(255, 255, 255));
  cv::putText(page, heading, {kMargin, 24}, kFont, heading_scale, kInk, 1, cv::LINE_AA);
  for (int i = 0; i < n; ++i) {
    const int x = kMargin + i * (panel.width + kGap);
    const std::string& title = panels[static_cast<std::size_t>(i)].title;
    cv::putText(page, title, {x, heading_h + 18}, kFont, fitting_scale(title, title_scale, panel.width), kInk, 1,
                cv::LINE_AA);
    cv::Mat3b big;
    cv::resize(panels[static_cast<std::size_t>(i)].image, big, panel, 0, 0, cv::INTER_NEAREST);
    big.copyTo(page(cv::Rect(x, heading_h + title_h, panel.width, panel.height)));
    cv::rectangle(page, cv::Rect(x - 1, heading_h + title_h - 1, panel.width + 2, panel.height + 2), kFrame, 1);
  }
  if (!legend.empty()) {
    cv::putText(page, legend_title, {kMargin, legend_top + 14}, kFont, legend_scale, kInk, 1, cv::LINE_AA);
    for (std::size_t k = 0; k < legend.size(); ++k) {
      const int col = static_cast<int>(k) / legend_rows;
      const int row = static_cast<int>(k) % legend_rows;
      const int x = kMargin + col * column_w;
      const int y = legend_top + 24 + row * legend_row_h;
      const cv::Rect box(x, y, swatch, swatch);
      page(box).setTo(legend[k].colour);
      cv::rectangle(page, box, kFrame, 1);
      cv::putText(page, legend[k].label, {x + swatch + 8, y + swatch - 2}, kFont, legend_scale, kInk, 1, cv::LINE_AA);
    }
  }
  return page;
}

void write_png(const std::filesystem::path& file, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", image, bytes)) throw InputError(file, "cannot encode the image as PNG");
  core::write_file_atomically(file, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace centrist::tools
