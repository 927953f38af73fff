#pragma once
// The size an image file declares, read from its header before anything is decoded. OpenCV's decoders allocate
// the whole image that the header declares (up to 2^30 pixels), so a file of a few kilobytes can ask for
// gigabytes; reading the header first lets the caller refuse it while it is still bytes.
//
// The formats are the ones cgpip reads (datasets: .png .jpg .jpeg .bmp .tif .tiff), told apart by their
// signatures, not by the file name:
//   PNG   the IHDR chunk, which the format puts first;
//   JPEG  the first start-of-frame segment (SOF0..SOF15, not DHT, JPG or DAC), found by walking the segments;
//   BMP   the DIB header (BITMAPCOREHEADER or any later one);
//   TIFF  every image file directory of the chain (classic TIFF, both byte orders), each page counted.

#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace cgpip::image_input {

enum class ImageFormat { png, jpeg, bmp, tiff };

struct ImageHeader {
  ImageFormat format = ImageFormat::png;
  std::uint32_t width = 0, height = 0;  // of the first page, as OpenCV decodes it (a TIFF's Orientation applied)
  std::uint32_t pages = 1;              // TIFF only: the directories in the chain, up to kMaxPagesRead + 1
  std::uint64_t pixels = 0;             // width x height summed over the pages
};

// Directories read in a TIFF chain; a chain longer than this reports kMaxPagesRead + 1 pages, and a chain that
// loops back on itself is read until then.
inline constexpr std::uint32_t kMaxPagesRead = 256;

// nullopt when the bytes are none of the four formats, or the header is cut short or malformed (a zero width or
// height, a segment or directory that points outside the bytes).
std::optional<ImageHeader> read_image_header(std::span<const unsigned char> bytes);

std::string to_string(ImageFormat format);  // "PNG", "JPEG", "BMP", "TIFF"

}  // namespace cgpip::image_input
