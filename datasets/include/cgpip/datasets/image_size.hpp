#pragma once
// The one spelling of an image size on a command line: WIDTHxHEIGHT, such as 320x240.

#include <optional>
#include <string_view>

#include <opencv2/core/types.hpp>

namespace cgpip {

// Digits, 'x' or 'X', digits; both sides 1..100000 and nothing else (no sign, space or suffix). nullopt for
// anything else, so that each caller can name its own option in the error.
std::optional<cv::Size> parse_image_size(std::string_view text);

}  // namespace cgpip
