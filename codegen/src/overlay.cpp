#include "cgpip/codegen/overlay.hpp"

#include <algorithm>
#include <string>
#include <utility>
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

namespace {

cv::Scalar bgr(const unsigned char (&c)[3]) { return cv::Scalar(c[0], c[1], c[2]); }

cv::Mat tint(const cv::Mat& image, const cv::Mat& where, const cv::Scalar& colour) {
  cv::Mat solid(image.size(), image.type(), colour), tinted;
  cv::addWeighted(image, 0.35, solid, 0.65, 0.0, tinted);
  cv::Mat out = image.clone();
  tinted.copyTo(out, where);
  return out;
}

}  // namespace

cv::Mat truth_overlay(const cv::Mat& frame, const cv::Mat& mask, const cv::Mat& truth) {
  cv::Mat picture;
  if (frame.channels() == 1)
    cv::cvtColor(frame, picture, cv::COLOR_GRAY2BGR);
  else
    picture = frame.clone();
  const cv::Mat found = (mask != 0) & (truth != 0), false_alarm = (mask != 0) & (truth == 0),
                missed = (mask == 0) & (truth != 0);
  picture = tint(picture, found, bgr(kFoundBgr));
  picture = tint(picture, false_alarm, bgr(kFalseAlarmBgr));
  picture = tint(picture, missed, bgr(kMissedBgr));

  // The legend: a white strip with a swatch and a word per colour, scaled to the picture's width.
  const double scale = std::max(0.3, picture.cols / 640.0);
  const int height = static_cast<int>(22 * scale) + 6;
  cv::Mat legend(height, picture.cols, picture.type(), cv::Scalar(255, 255, 255));
  const std::pair<const char*, cv::Scalar> entries[] = {
      {"found", bgr(kFoundBgr)}, {"false alarm", bgr(kFalseAlarmBgr)}, {"missed", bgr(kMissedBgr)}};
  int x = 4;
  for (const auto& [word, colour] : entries) {
    const int box = height - 8;
    cv::rectangle(legend, cv::Rect(x, 4, box, box), colour, cv::FILLED);
    x += box + 4;
    cv::putText(legend, word, cv::Point(x, height - 7), cv::FONT_HERSHEY_SIMPLEX, 0.5 * scale, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    x += static_cast<int>(std::string(word).size() * 10 * scale) + 12;
  }
  cv::Mat out;
  cv::vconcat(picture, legend, out);
  return out;
}

}  // namespace cgpip::codegen
