// truth_overlay: every pixel coloured by how the detection compares with the ground truth, and a legend below.

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>

#include "cgpip/codegen/overlay.hpp"

using cgpip::codegen::truth_overlay;

TEST_CASE("truth_overlay: found, false alarm and missed pixels take their colours, the background stays") {
  cv::RNG rng(7);
  cv::Mat frame(60, 80, CV_8UC3), mask(60, 80, CV_8UC1), truth(60, 80, CV_8UC1);
  rng.fill(frame, cv::RNG::UNIFORM, 0, 256);
  rng.fill(mask, cv::RNG::UNIFORM, 0, 2);
  rng.fill(truth, cv::RNG::UNIFORM, 0, 2);
  mask *= 255;
  truth *= 255;
  const cv::Mat out = truth_overlay(frame, mask, truth);
  REQUIRE(out.cols == frame.cols);
  REQUIRE(out.rows > frame.rows);  // the legend
  REQUIRE(out.type() == CV_8UC3);
  int found = 0, false_alarms = 0, missed = 0;
  for (int y = 0; y < frame.rows; ++y)
    for (int x = 0; x < frame.cols; ++x) {
      const cv::Vec3b in = frame.at<cv::Vec3b>(y, x), px = out.at<cv::Vec3b>(y, x);
      const bool m = mask.at<uchar>(y, x) != 0, t = truth.at<uchar>(y, x) != 0;
      // 65% of the colour: its strongest channel is pulled up, whatever the frame was.
      if (m && t) {
        CHECK(px[1] >= 0.65 * cgpip::codegen::kFoundBgr[1]);
        ++found;
      } else if (m) {
        CHECK(px[2] >= 0.65 * cgpip::codegen::kFalseAlarmBgr[2]);
        ++false_alarms;
      } else if (t) {
        CHECK(px[0] >= 0.65 * cgpip::codegen::kMissedBgr[0]);
        ++missed;
      } else {
        CHECK(px == in);
      }
    }
  CHECK(found > 0);
  CHECK(false_alarms > 0);
  CHECK(missed > 0);
}

TEST_CASE("truth_overlay: a perfect detection has no false-alarm or missed colour, a grey frame becomes colour") {
  cv::Mat frame(40, 40, CV_8UC1, cv::Scalar(0)), truth = cv::Mat::zeros(40, 40, CV_8UC1);
  truth(cv::Rect(10, 10, 20, 20)).setTo(255);
  const cv::Mat out = truth_overlay(frame, truth, truth);
  REQUIRE(out.type() == CV_8UC3);
  const cv::Vec3b inside = out.at<cv::Vec3b>(20, 20), outside = out.at<cv::Vec3b>(2, 2);
  CHECK(inside[1] > inside[0]);
  CHECK(inside[1] > inside[2]);
  CHECK(outside == cv::Vec3b(0, 0, 0));
}
