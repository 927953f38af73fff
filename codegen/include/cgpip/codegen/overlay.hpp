#pragma once
// The picture of a detection, as the thesis' figures show it: the mask tinted red over the input and
// outlined. `cgpip apply` and the export report draw it with this. Where the ground truth is known (a
// training run's images, the dashboard), truth_overlay shows the errors instead.

#include <opencv2/core/mat.hpp>

namespace cgpip::codegen {

// The frame (BGR or grey, 8 bit) with the mask (CV_8UC1, non-zero = detected) tinted red and outlined.
cv::Mat detection_overlay(const cv::Mat& frame, const cv::Mat& mask);

// The frame with each pixel of the detection judged against the ground truth (both CV_8UC1, non-zero =
// object): found (true positive) tinted green, false alarms (false positive) red, missed (false negative)
// blue; right background is left as it is. A legend strip naming the three colours is added below, so the
// picture reads on its own.
cv::Mat truth_overlay(const cv::Mat& frame, const cv::Mat& mask, const cv::Mat& truth);

// The colours of truth_overlay (BGR), for a page that draws its own legend.
inline constexpr unsigned char kFoundBgr[3] = {60, 200, 60}, kFalseAlarmBgr[3] = {40, 40, 230},
                               kMissedBgr[3] = {230, 120, 30};

}  // namespace cgpip::codegen
