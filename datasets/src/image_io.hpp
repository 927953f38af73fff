#pragma once
// Reading image files for the dataset loader; every failure is a DatasetError naming the file.

#include <opencv2/core.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace cgpip::detail {

bool has_image_extension(const std::filesystem::path& file);

// The 8-bit frame and, for a multi-page TIFF, every page (as stored; pages.size() > 1 only then).
struct InputImage {
  cv::Mat frame;
  std::vector<cv::Mat> pages;
};
InputImage read_input_image(const std::filesystem::path& file);

// A mask file reduced to one channel of its own depth (the largest colour channel, so a colour mask drawn in any
// colour keeps its foreground).
cv::Mat read_mask_file(const std::filesystem::path& file);

// A Type A target: grey, CV_32FC1, 0..255 (16-bit files scaled like frames).
cv::Mat read_target_image(const std::filesystem::path& file);

std::string size_text(const cv::Size& size);  // "320x240"

}  // namespace cgpip::detail
