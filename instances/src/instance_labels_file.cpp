#include "cgpip/instances/instance_labels_file.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cgpip/image_input/read_image.hpp"
#include "cgpip/instances/label_instances.hpp"

namespace cgpip::instances {

namespace {

std::runtime_error file_error(const std::filesystem::path& path, const std::string& cause) {
  return std::runtime_error("instance labels " + path.string() + ": " + cause);
}

}  // namespace

cv::Mat read_instance_labels(const std::filesystem::path& path, std::optional<cv::Size> resize) {
  if (resize && (resize->width <= 0 || resize->height <= 0 ||
                 std::int64_t(resize->width) * resize->height > kMaxInstancePixels)) {
    throw std::invalid_argument("read_instance_labels: cannot resize to " + std::to_string(resize->width) + "x" +
                                std::to_string(resize->height));
  }
  cv::Mat raw;
  try {
    // Its size is checked in the header before anything is decoded: a small file cannot unpack into gigabytes.
    raw = image_input::read_image_file(path, cv::IMREAD_UNCHANGED);
  } catch (const image_input::ImageFileError& e) {
    throw file_error(path, e.what());
  }
  if (raw.type() != CV_16UC1 && raw.type() != CV_8UC1) {
    throw file_error(path, "it is " + cv::typeToString(raw.type()) +
                               ", but instance labels are one channel of 8 or 16 bit (CV_8UC1 or CV_16UC1)");
  }
  cv::Mat labels;
  raw.convertTo(labels, CV_32S);
  if (resize && *resize != labels.size()) {
    cv::Mat resized;
    cv::resize(labels, resized, *resize, 0, 0, cv::INTER_NEAREST);
    labels = resized;
  }
  return labels;
}

}  // namespace cgpip::instances
