#include "tools/draw_confusion.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include <opencv2/imgproc.hpp>

namespace centrist::tools {
namespace {

cv::Mat1d row_rates(const cv::Mat1d& counts) {
  cv::Mat1d rates = counts.clone();
  for (int r = 0; r < rates.rows; ++r) {
    const double total = cv::sum(rates.row(r))[0];
    if (total > 0) rates.row(r) /= total;
  }
  return rates;
}

// White -> dark blue; text flips to white on dark cells.
cv::Scalar shade(double rate) {
  const double t = std::clamp(rate, 0.0, 1.0);
  return cv::Scalar(255 - 120 * t, 255 - 200 * t, 255 - 230 * t);
}

}  // namespace

cv::Mat3b draw_confusion_matrix(const cv::Mat1d& counts, const std::vector<std::string>& class_names,
                                const std::string& title) {
  const int n = counts.rows;
  const cv::Mat1d rates = row_rates(counts);
  const int cell = 44;
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  int label_width = 0;
  for (const auto& name : class_names) {
    int baseline = 0;
    label_width = std::max(label_width, cv::getTextSize(name, font, 0.5, 1, &baseline).width);
  }
  const int left = label_width + 20;
  const int top = label_width + 70;  // rotated predicted-class labels go above the grid
  const int width = left + n * cell + 20;
  const int height = top + n * cell + 40;
  cv::Mat3b image(height, width, cv::Vec3b(255, 255, 255));

  cv::putText(image, title, {10, 26}, font, 0.65, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(image, "predicted", {left + n * cell / 2 - 40, 50}, font, 0.5, cv::Scalar(80, 80, 80), 1, cv::LINE_AA);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const cv::Rect box(left + c * cell, top + r * cell, cell, cell);
      const double rate = rates(r, c);
      cv::rectangle(image, box, shade(rate), cv::FILLED);
      cv::rectangle(image, box, cv::Scalar(220, 220, 220), 1);
      if (rate >= 0.005) {
        char text[8];
        std::snprintf(text, sizeof text, "%.0f", rate * 100.0);
        int baseline = 0;
        const cv::Size size = cv::getTextSize(text, font, 0.45, 1, &baseline);
        const cv::Scalar ink = rate > 0.55 ? cv::Scalar(255, 255, 255) : cv::Scalar(30, 30, 30);
        cv::putText(image, text, {box.x + (cell - size.width) / 2, box.y + (cell + size.height) / 2}, font, 0.45,
                    ink, 1, cv::LINE_AA);
      }
    }
    cv::rectangle(image, cv::Rect(left + r * cell, top + r * cell, cell, cell), cv::Scalar(0, 0, 160), 2);
  }
  // Row labels (true class) and rotated column labels (predicted class).
  for (int i = 0; i < n; ++i) {
    const std::string& name = class_names[static_cast<std::size_t>(i)];
    int baseline = 0;
    const cv::Size size = cv::getTextSize(name, font, 0.5, 1, &baseline);
    cv::putText(image, name, {left - 8 - size.width, top + i * cell + cell / 2 + 5}, font, 0.5, cv::Scalar(0, 0, 0),
                1, cv::LINE_AA);
    cv::Mat3b label(cell, label_width + 10, cv::Vec3b(255, 255, 255));
    cv::putText(label, name, {2, cell / 2 + 5}, font, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::Mat3b rotated;
    cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const cv::Rect dst(left + i * cell, top - rotated.rows - 4, rotated.cols, rotated.rows);
    if (dst.y >= 0) rotated.copyTo(image(dst));
  }
  cv::putText(image, "rows: true class, columns: predicted class, cells: % of the row", {10, height - 14}, font,
              0.45, cv::Scalar(80, 80, 80), 1, cv::LINE_AA);
  return image;
}

std::string confusion_matrix_csv(const cv::Mat1d& counts, const std::vector<std::string>& class_names) {
  const cv::Mat1d rates = row_rates(counts);
  std::ostringstream out;
  out << "true\\predicted";
  for (const auto& name : class_names) out << ',' << name;
  out << '\n';
  for (int r = 0; r < rates.rows; ++r) {
    out << class_names[static_cast<std::size_t>(r)];
    for (int c = 0; c < rates.cols; ++c) out << ',' << rates(r, c);
    out << '\n';
  }
  return out.str();
}

}  // namespace centrist::tools
