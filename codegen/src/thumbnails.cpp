#include "thumbnails.hpp"

#include <cstdio>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base64.hpp"
#include "cgpip/functions/ops.hpp"

namespace cgpip::codegen {

cv::Mat scaled_to_width(const cv::Mat& image, int width) {
  const int height = std::max(1, image.rows * width / std::max(1, image.cols));
  cv::Mat out;
  cv::resize(image, out, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  return out;
}

cv::Mat thumbnail(const cv::Mat& image, int width, std::string* range) {
  double lo = 0, hi = 0;
  cv::minMaxLoc(image, &lo, &hi);
  if (range) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "[%.4g, %.4g]", lo, hi);
    *range = buf;
  }
  cv::Mat eight;
  if (hi > lo)
    image.convertTo(eight, CV_8U, 255.0 / (hi - lo), -lo * 255.0 / (hi - lo));
  else
    eight = ops::saturate8(image);
  return scaled_to_width(eight, width);
}

std::string png_bytes(const cv::Mat& image) {
  std::vector<unsigned char> buf;
  if (!cv::imencode(".png", image, buf)) throw std::runtime_error("cannot encode a PNG image");
  return std::string(buf.begin(), buf.end());
}

std::string png_data_uri(const cv::Mat& image) { return "data:image/png;base64," + base64(png_bytes(image)); }

std::string jpeg_data_uri(const cv::Mat& image) {
  std::vector<unsigned char> buf;
  if (!cv::imencode(".jpg", image, buf, {cv::IMWRITE_JPEG_QUALITY, 88}))
    throw std::runtime_error("cannot encode a JPEG image");
  return "data:image/jpeg;base64," + base64(std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

}  // namespace cgpip::codegen
