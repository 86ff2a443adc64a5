// Draws a tracker result on a frame, like the paper's Figure 21: the box,
// the centre and an arrow along the marker's direction.
#pragma once

#include <opencv2/core.hpp>

#include "tracker/marker_tracker.h"

namespace ldy::tracker {

void draw_overlay(cv::Mat& bgr, const TrackResult& result);

}  // namespace ldy::tracker
