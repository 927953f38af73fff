#include "cgpip/datasets/planes.hpp"

#include <opencv2/core/check.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <cstring>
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

namespace cgpip {

bool planes_are_frames(const cv::Mat& frame, const std::vector<cv::Mat>& planes) {
  const std::vector<cv::Mat> own = frame_to_planes(frame);
  if (own.size() != planes.size()) return false;
  for (std::size_t i = 0; i < own.size(); ++i)
    if (own[i].size() != planes[i].size() || own[i].type() != planes[i].type() ||
        cv::norm(own[i], planes[i], cv::NORM_INF) != 0)
      return false;
  return true;
}

std::vector<unsigned char> pack_planes(const std::vector<cv::Mat>& planes) {
  std::vector<unsigned char> out;
  for (const cv::Mat& plane : planes) {
    if (plane.type() != CV_32FC1) throw std::invalid_argument("pack_planes: a plane is not CV_32FC1");
    const cv::Mat dense = plane.isContinuous() ? plane : plane.clone();
    const auto* begin = dense.ptr<unsigned char>();
    out.insert(out.end(), begin, begin + dense.total() * dense.elemSize());
  }
  return out;
}

std::vector<cv::Mat> unpack_planes(std::span<const unsigned char> bytes, cv::Size size, const std::string& what) {
  const std::size_t plane_bytes = static_cast<std::size_t>(size.area()) * sizeof(float);
  if (plane_bytes == 0 || bytes.size() % plane_bytes != 0 || bytes.empty() ||
      bytes.size() / plane_bytes > kMaxCarriedPlanes)
    throw std::invalid_argument(what + ": " + std::to_string(bytes.size()) + " bytes are not 1 to " +
                                std::to_string(kMaxCarriedPlanes) + " planes of " + std::to_string(size.width) + "x" +
                                std::to_string(size.height) + " floats");
  std::vector<cv::Mat> planes;
  for (std::size_t offset = 0; offset < bytes.size(); offset += plane_bytes) {
    cv::Mat plane(size, CV_32FC1);
    std::memcpy(plane.ptr(), bytes.data() + offset, plane_bytes);
    if (!cv::checkRange(plane, true, nullptr, -1e30, 1e30))
      throw std::invalid_argument(what + ": plane " + std::to_string(planes.size()) +
                                  " holds a value that is not finite");
    planes.push_back(std::move(plane));
  }
  return planes;
}

}  // namespace cgpip
