#pragma once
// The picture of a detection, as the thesis' figures show it: the mask tinted red over the input and
// outlined. Training runs, `cgpip apply` and the export report all draw it with this.

#include <opencv2/core/mat.hpp>

namespace cgpip::codegen {

// The frame (BGR or grey, 8 bit) with the mask (CV_8UC1, non-zero = detected) tinted red and outlined.
cv::Mat detection_overlay(const cv::Mat& frame, const cv::Mat& mask);

}  // namespace cgpip::codegen
