// Horizontal bar chart of speed ratios ours/peer on a log scale, drawn with
// OpenCV: bars grouped under their program's name, each labelled with its
// stage and peer, anchored at ratio 1 (bars to the left: ours is faster),
// a vertical line at 1, 1-2-5 grid lines, a title and the value at the end
// of each bar.
//
//   cv::Mat3b chart = draw_ratio_chart(bars, "centrist vs peers (same run)");
//   cv::imwrite("latest.png", chart);
//
// Cost: O(bars) drawing calls; the image is 1400 px wide and about
// 40 px high per bar.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace centrist::bench {

struct RatioBar {
  std::string group;  ///< program name, e.g. "bench_svm_compare" (consecutive bars share a header)
  std::string stage;  ///< what is measured, e.g. "train, 1500 x 4200"
  std::string peer;   ///< e.g. "LIBSVM"
  double ratio = 0;   ///< ours / peer, > 0
};

/// Draws the chart. Bars with a ratio that is not positive are drawn as
/// "n/a" with no bar.
cv::Mat3b draw_ratio_chart(const std::vector<RatioBar>& bars, const std::string& title);

}  // namespace centrist::bench
