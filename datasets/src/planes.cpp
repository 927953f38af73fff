#include "cgpip/datasets/planes.hpp"

#include <opencv2/core/check.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <stdexcept>
#include <string>

namespace cgpip {
namespace {

constexpr std::array<std::string_view, kColourPlanes> kPlaneNames{"grey", "red",        "green", "blue",
                                                                  "hue",  "saturation", "value"};

[[noreturn]] void reject(const cv::Mat& frame, const char* why) {
  throw std::invalid_argument(std::string("unsupported frame type ") + cv::typeToString(frame.type()) + ": " + why);
}

cv::Mat to_bgr8(const cv::Mat& frame) {
  cv::Mat eight = to_8bit_frame(frame);
  if (eight.channels() == 3) return eight;
  cv::Mat bgr;
  cv::cvtColor(eight, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

cv::Mat as_float(const cv::Mat& eight) {
  cv::Mat f;
  eight.convertTo(f, CV_32F);
  return f;
}

}  // namespace

std::span<const std::string_view> colour_plane_names() { return kPlaneNames; }

cv::Mat to_8bit_frame(const cv::Mat& frame) {
  if (frame.empty()) throw std::invalid_argument("empty frame");
  const int channels = frame.channels();
  if (channels != 1 && channels != 3 && channels != 4) reject(frame, "expected 1, 3 or 4 channels");
  cv::Mat eight;
  switch (frame.depth()) {
    case CV_8U:
      eight = frame;
      break;
    case CV_16U:
      frame.convertTo(eight, CV_8U, 255.0 / 65535.0);
      break;
    default:
      reject(frame, "expected 8 or 16 bit unsigned");
  }
  if (channels == 4) {
    cv::Mat bgr;
    cv::cvtColor(eight, bgr, cv::COLOR_BGRA2BGR);
    return bgr;
  }
  return eight;
}

std::vector<cv::Mat> frame_to_planes(const cv::Mat& frame) {
  const cv::Mat bgr = to_bgr8(frame);
  cv::Mat grey, hsv;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV_FULL);
  std::vector<cv::Mat> bgr_planes, hsv_planes;
  cv::split(bgr, bgr_planes);
  cv::split(hsv, hsv_planes);
  return {as_float(grey),          as_float(bgr_planes[2]), as_float(bgr_planes[1]), as_float(bgr_planes[0]),
          as_float(hsv_planes[0]), as_float(hsv_planes[1]), as_float(hsv_planes[2])};
}

cv::Mat page_to_plane(const cv::Mat& page) {
  const cv::Mat eight = to_8bit_frame(page);
  if (eight.channels() == 1) return as_float(eight);
  cv::Mat grey;
  cv::cvtColor(eight, grey, cv::COLOR_BGR2GRAY);
  return as_float(grey);
}

}  // namespace cgpip
