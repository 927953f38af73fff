#pragma once
// Instance label images on disk: the ground truth of instance segmentation (a 16-bit PNG per image, 0 background,
// k the k-th object, as the shared DSB2018 sample's labels16/ holds them). The files are untrusted input.

#include <filesystem>
#include <optional>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

namespace cgpip::instances {

// The labels as CV_32SC1. The file must decode (cv::IMREAD_UNCHANGED) to one channel of 16 or 8 bit; a colour or
// float image is refused rather than converted, because converting would invent labels. resize, when given and
// different, uses nearest-neighbour interpolation: labels are names, and blending two of them names a third.
// Throws std::runtime_error naming the file and the cause for a file that does not decode, a type that is not
// labels, or a header that declares more than image_input's kMaxImagePixels (read_image.hpp, checked before it
// is decoded); and
// std::invalid_argument for a resize that is not positive or is too large.
cv::Mat read_instance_labels(const std::filesystem::path& path, std::optional<cv::Size> resize = std::nullopt);

}  // namespace cgpip::instances
