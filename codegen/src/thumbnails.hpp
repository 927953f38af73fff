#pragma once
// Small pictures of intermediate images for the graph and the report.

#include <string>

#include <opencv2/core/mat.hpp>

namespace cgpip::codegen {

// An 8-bit grey picture of a CV_32FC1 image `width` pixels wide: scaled from its own [min, max] to 0..255,
// so that every node's structure shows whatever its range (a constant image shows its value saturated to
// 0..255). *range, when given, gets "[min, max]".
cv::Mat thumbnail(const cv::Mat& image, int width, std::string* range = nullptr);

// An image (8-bit, 1 or 3 channels) resized to `width` pixels wide.
cv::Mat scaled_to_width(const cv::Mat& image, int width);

// PNG bytes of an 8-bit image.
std::string png_bytes(const cv::Mat& image);
// "data:image/png;base64,..."
std::string png_data_uri(const cv::Mat& image);
// "data:image/jpeg;base64,...": photographs (overlays) at a tenth of the PNG's size.
std::string jpeg_data_uri(const cv::Mat& image);

}  // namespace cgpip::codegen
