#include "cgpip/codegen/overlay.hpp"

#include <vector>

#include <opencv2/imgproc.hpp>

namespace cgpip::codegen {

cv::Mat detection_overlay(const cv::Mat& frame, const cv::Mat& mask) {
  cv::Mat bgr;
  if (frame.channels() == 1)
    cv::cvtColor(frame, bgr, cv::COLOR_GRAY2BGR);
  else
    bgr = frame.clone();
  cv::Mat red(bgr.size(), bgr.type(), cv::Scalar(0, 0, 255));
  cv::Mat tinted;
  cv::addWeighted(bgr, 0.3, red, 0.7, 0.0, tinted);
  tinted.copyTo(bgr, mask);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask != 0, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(bgr, contours, -1, cv::Scalar(0, 0, 255), 2, cv::LINE_8);
  return bgr;
}

}  // namespace cgpip::codegen
