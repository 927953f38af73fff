#include "cgpip/instances/instance_labels_file.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cgpip/instances/label_instances.hpp"

namespace cgpip::instances {

namespace {

std::runtime_error file_error(const std::filesystem::path& path, const std::string& cause) {
  return std::runtime_error("instance labels " + path.string() + ": " + cause);
}

// A PNG states its size in its first chunk: checking it there refuses a small file that would decode to gigabytes
// before anything is decoded. Other formats are checked after decoding, bounded by OpenCV's own pixel limit.
void check_png_header(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 24> head{};
  if (!in.read(reinterpret_cast<char*>(head.data()), head.size())) return;
  const std::array<unsigned char, 8> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!std::equal(signature.begin(), signature.end(), head.begin())) return;
  auto be32 = [&](int at) {
    return (std::uint32_t(head[at]) << 24) | (std::uint32_t(head[at + 1]) << 16) | (std::uint32_t(head[at + 2]) << 8) |
           std::uint32_t(head[at + 3]);
  };
  const std::uint64_t width = be32(16), height = be32(20);
  if (width * height > std::uint64_t(kMaxInstancePixels)) {
    throw file_error(path, "its PNG header says " + std::to_string(width) + "x" + std::to_string(height) +
                               ", more than the " + std::to_string(kMaxInstancePixels) + " pixels allowed");
  }
}

}  // namespace

cv::Mat read_instance_labels(const std::filesystem::path& path, std::optional<cv::Size> resize) {
  if (resize && (resize->width <= 0 || resize->height <= 0 ||
                 std::int64_t(resize->width) * resize->height > kMaxInstancePixels)) {
    throw std::invalid_argument("read_instance_labels: cannot resize to " + std::to_string(resize->width) + "x" +
                                std::to_string(resize->height));
  }
  if (!std::filesystem::is_regular_file(path)) throw file_error(path, "no such file");
  check_png_header(path);
  const cv::Mat raw = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (raw.empty()) throw file_error(path, "it does not decode as an image");
  if (std::int64_t(raw.total()) > kMaxInstancePixels) {
    throw file_error(path, std::to_string(raw.cols) + "x" + std::to_string(raw.rows) + " is more than the " +
                               std::to_string(kMaxInstancePixels) + " pixels allowed");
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
