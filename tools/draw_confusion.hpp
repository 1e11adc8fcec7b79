// Confusion matrices drawn as PNG images a person reads at a glance: true
// classes down the rows, predicted classes across, each cell shaded by its
// row-normalised rate and labelled with it (in percent), the diagonal framed.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace centrist::tools {

/// @param counts classes x classes, counts(true, predicted)
/// @param title  drawn above the matrix
cv::Mat3b draw_confusion_matrix(const cv::Mat1d& counts, const std::vector<std::string>& class_names,
                                const std::string& title);

/// Row-normalised rates as CSV (header row of predicted names, first column true names).
std::string confusion_matrix_csv(const cv::Mat1d& counts, const std::vector<std::string>& class_names);

}  // namespace centrist::tools
