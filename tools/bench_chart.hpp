// The chart of `centrist bench` (bench.png): one bar per thread count, the
// median time of each stage stacked in pipeline order, so that where the
// time goes and what more threads buy are read at a glance. Axis with
// labelled ticks (seconds), a legend of the stages, the speed-up under each
// bar. Drawn with OpenCV (no plotting library).
//
//   cv::imencode(".png", draw_bench_chart(result, params, "centrist bench, 300 images"), png);
//
// Cost: drawing a ~900 x 520 image, well under a millisecond of work.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "classifiers/pipeline/stage_bench.hpp"

namespace centrist::tools {

/// @throws std::invalid_argument when `result` has no stage.
cv::Mat3b draw_bench_chart(const pipeline::BenchResult& result, const pipeline::BenchParams& params, const std::string& title);

}  // namespace centrist::tools
