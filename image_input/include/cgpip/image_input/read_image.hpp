#pragma once
// Reading an image file with its size bounded before it is decoded (image_header.hpp). Every failure is an
// ImageFileError whose message says why, without the path: callers add the path, or the field, they know it by.

#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "cgpip/image_input/image_header.hpp"

namespace cgpip::image_input {

// One file: its bytes on disk, and what its header may declare. 2^25 pixels is a 33-megapixel photo, 45 times a
// 1280x960 frame and 400 times the 320x240 that cgpip evolves on; a TIFF's pages count together, since each becomes
// an input plane.
inline constexpr std::uintmax_t kMaxImageFileBytes = std::uintmax_t{256} << 20;
inline constexpr std::uint64_t kMaxImagePixels = std::uint64_t{1} << 25;
inline constexpr std::uint32_t kMaxImagePages = 64;

class ImageFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws unless the header is within kMaxImagePixels and kMaxImagePages.
void check_image_header(const ImageHeader& header);
// The header of bytes that must be one of the four formats and within the limits.
ImageHeader checked_image_header(std::span<const unsigned char> bytes);

// A regular file of at most kMaxImageFileBytes whose header passes checked_image_header: its bytes.
std::vector<unsigned char> read_image_bytes(const std::filesystem::path& file);
// The file decoded by OpenCV (cv::imdecode with `flags`) after read_image_bytes; a file OpenCV cannot decode, or
// decodes to nothing, throws.
cv::Mat read_image_file(const std::filesystem::path& file, int flags);
// Decoded from bytes already read, which checked_image_header must pass.
cv::Mat decode_image(std::span<const unsigned char> bytes, int flags);

}  // namespace cgpip::image_input
