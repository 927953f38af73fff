// BlueCupFilter: an object detector evolved by cgpip (Cartesian Genetic Programming for Image Processing)
// and exported by `cgpip export`.
//
// From best.json; a fixed test genome.
//
// It depends only on OpenCV (core, imgproc) and on cgpip_ops.hpp, written next to it: the very functions
// cgpip trained it with, so it computes the same pixels. C++17.

#include "BlueCupFilter.hpp"

#include <cstddef>
#include <stdexcept>
#include <string>

#include <opencv2/core/check.hpp>
#include <opencv2/imgproc.hpp>

#include "cgpip_ops.hpp"

cv::Mat BlueCupFilter::apply(const cv::Mat& frame) { return applyPlanes(planesFromFrame(frame, kUsedPlanes)); }

cv::Mat BlueCupFilter::applyPlanes(const std::vector<cv::Mat>& planes) {
  return cgpip::ops::binarize(output(planes), kThreshold, kInverse);
}

cv::Mat BlueCupFilter::output(const std::vector<cv::Mat>& planes) {
  checkPlanes(planes);
  const cv::Mat& grey = planes[0];
  const cv::Mat& red = planes[1];

  // gauss2, P1 = 5, P2 = 7: Gaussian blur odd_size(P1) x odd_size(P2) (3..17), sigma from each size.
  const cv::Mat node2 = cgpip::ops::gauss2(red, 5, 7);

  // sub: a - b, clamped to +-kLimit.
  const cv::Mat node3 = cgpip::ops::sub(node2, grey);

  // threshold, P0 = 12.5: 255 where a > P0 (exact double compare, NaN -> 0), else 0.
  const cv::Mat node4 = cgpip::ops::threshold(node3, 12.5);

  return node4;
}

std::vector<cv::Mat> BlueCupFilter::planesFromFrame(const cv::Mat& frame, unsigned which) {
  // cgpip's frame_to_planes: an 8-bit BGR frame (grey as three equal channels, BGRA without alpha); grey by
  // BGR2GRAY, hue, saturation and value by BGR2HSV_FULL (the hue circle spans 0..255), each plane as float.
  cv::Mat bgr;
  if (frame.type() == CV_8UC3) {
    bgr = frame;
  } else if (frame.type() == CV_8UC1) {
    cv::cvtColor(frame, bgr, cv::COLOR_GRAY2BGR);
  } else if (frame.type() == CV_8UC4) {
    cv::cvtColor(frame, bgr, cv::COLOR_BGRA2BGR);
  } else {
    throw std::invalid_argument("BlueCupFilter: expected an 8-bit BGR, grey or BGRA frame, got " + cv::typeToString(frame.type()));
  }
  std::vector<cv::Mat> planes(kPlaneCount);
  cv::Mat channel;
  if (which & 0x01u) {
    cv::cvtColor(bgr, channel, cv::COLOR_BGR2GRAY);
    channel.convertTo(planes[0], CV_32F);
  }
  for (int k = 1; k <= 3; ++k) {
    if (!(which & (1u << k))) continue;
    cv::extractChannel(bgr, channel, 3 - k);  // red, green and blue are BGR channels 2, 1 and 0
    channel.convertTo(planes[k], CV_32F);
  }
  if (which & 0x70u) {
    cv::Mat hsv;
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV_FULL);
    for (int k = 4; k <= 6; ++k) {
      if (!(which & (1u << k))) continue;
      cv::extractChannel(hsv, channel, k - 4);
      channel.convertTo(planes[k], CV_32F);
    }
  }
  return planes;
}

void BlueCupFilter::checkPlanes(const std::vector<cv::Mat>& planes) {
  if (planes.size() != static_cast<std::size_t>(kPlaneCount))
    throw std::invalid_argument("BlueCupFilter: expected " + std::to_string(kPlaneCount) + " planes, got " +
                                std::to_string(planes.size()));
  const int used[] = {0, 1};
  for (const int k : used) {
    const cv::Mat& plane = planes[static_cast<std::size_t>(k)];
    if (plane.empty() || plane.type() != CV_32FC1 || plane.size() != planes[static_cast<std::size_t>(used[0])].size())
      throw std::invalid_argument("BlueCupFilter: plane " + std::to_string(k) + " must be a CV_32FC1 image of the frame size");
  }
}
