#pragma once
// The input planes a CGP-IP program reads (CGP-IP.md "Images and inputs").

#include <opencv2/core.hpp>

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace cgpip {

inline constexpr int kColourPlanes = 7;

// "grey", "red", "green", "blue", "hue", "saturation", "value": the order of frame_to_planes.
std::span<const std::string_view> colour_plane_names();

// Brings a frame to 8 bit with 1 or 3 channels, the two forms every later step accepts:
//   CV_8UC1, CV_8UC3    unchanged (shares the data);
//   CV_8UC4             alpha dropped (BGRA -> BGR);
//   CV_16UC1/3/4        scaled by 255/65535 (a fixed scale, so a frame's values never depend on its content),
//                       then as above.
// Anything else (other depths, 2 channels, empty) throws std::invalid_argument naming the type.
cv::Mat to_8bit_frame(const cv::Mat& frame);

// A frame -> 7 CV_32FC1 planes in colour_plane_names() order, all in 0..255.
//   grey = BGR2GRAY (0.299 R + 0.587 G + 0.114 B); hue, saturation, value from COLOR_BGR2HSV_FULL, so the hue
//   circle spans 0..255 instead of OpenCV's default 0..180.
// Grey-frame rule: a CV_8UC1 (or 16-bit grey) frame is treated as BGR with three equal channels, so it also gives
//   7 planes: grey = red = green = blue = value = the pixel, hue = saturation = 0. A dataset that mixes grey and
//   colour images (or stores grey images as RGB files) therefore always has 7 planes, and a program evolved on
//   one runs on the other.
// Input types as for to_8bit_frame; anything else throws std::invalid_argument naming the type.
std::vector<cv::Mat> frame_to_planes(const cv::Mat& frame);

// One grey CV_32FC1 plane (0..255) from one page of a multi-page image; same input types as to_8bit_frame.
cv::Mat page_to_plane(const cv::Mat& page);

// Whether `planes` are exactly frame_to_planes(frame): then a frame alone carries them (a PNG); otherwise (the
// pages of a multi-page TIFF) the planes themselves must travel and be stored.
bool planes_are_frames(const cv::Mat& frame, const std::vector<cv::Mat>& planes);

// Planes beyond a frame's own, as the job store and the cluster's messages carry them: the CV_32FC1 planes one
// after the other, each row by row, in the machine's float format (IEEE 754, little-endian on every target of
// cgpip). No codec: the size is fixed by the frame's, so a few bytes can never unpack into many.
inline constexpr std::size_t kMaxCarriedPlanes = 64;
std::vector<unsigned char> pack_planes(const std::vector<cv::Mat>& planes);
// The planes of `bytes` for an image of `size`; throws std::invalid_argument naming `what` when the length is
// not a whole number (1 to kMaxCarriedPlanes) of planes of that size, or a value is not finite.
std::vector<cv::Mat> unpack_planes(std::span<const unsigned char> bytes, cv::Size size, const std::string& what);

}  // namespace cgpip
