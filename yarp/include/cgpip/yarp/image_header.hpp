#pragma once
// yarp::sig::Image on the wire (ROBOT-INTERFACES.md 1e): a 60-byte header that is also a Bottle prefix,
//   (mat <code> (depth imgSize quantum width height) {blob of imgSize bytes})
// followed by the pixel rows, each padded to `quantum` bytes. YARP's default quantum is 8, so a
// 320-wide RGB image has no padding and a 321-wide one has 3 bytes per row.
// Conversion to cv::Mat follows OpenCV's order: RGB on the wire becomes a BGR Mat, and back.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include <opencv2/core.hpp>

#include "cgpip/yarp/bottle.hpp"

namespace cgpip::yarp {

// Pixel codes (Image.h YarpVocabPixelTypesEnum): vocabs of the code's name.
namespace pixel {
inline constexpr Vocab rgb = vocab("rgb"), bgr = vocab("bgr"), mono = vocab("mono"), rgba = vocab("rgba"),
                       bgra = vocab("bgra"), mono16 = vocab("mo16"), mono_float = vocab("dec");
}
// Bytes per pixel of a known code, 0 if unknown.
int pixel_depth(Vocab code);

inline constexpr std::size_t kImageHeaderBytes = 60;
inline constexpr int kDefaultQuantum = 8;  // YARP_IMAGE_ALIGN

struct ImageHeader {
  Vocab pixel_code = pixel::rgb;
  std::int32_t depth = 3;       // bytes per pixel
  std::int32_t image_size = 0;  // row_stride * height
  std::int32_t quantum = kDefaultQuantum;
  std::int32_t width = 0;
  std::int32_t height = 0;
  // YARP <= 3.x puts an int16 "topIsLow" flag in the upper half of the quantum field; 0 is the normal
  // top-row-first image. 4.0 uses the whole field for the quantum; for normal images both are identical.
  std::int32_t top_is_low_flag = 0;

  std::int32_t row_stride() const;  // width*depth rounded up to quantum
  static ImageHeader make(Vocab code, int width, int height, int quantum = kDefaultQuantum);

  std::string encode() const;  // exactly 60 bytes
  // Checks every tag and that sizes agree (imgSize = stride*height, blob = imgSize); limits the size.
  static ImageHeader decode(std::string_view bytes60);
  static ImageHeader read_from(ByteSource& in);
  friend bool operator==(const ImageHeader&, const ImageHeader&) = default;
};

inline constexpr std::int32_t kMaxImageSide = 16384;
inline constexpr std::int64_t kMaxImageBytes = std::int64_t{256} << 20;

// Pixel rows padded to `quantum`, ready to follow the header on the wire. An 8-bit 3-channel Mat is
// taken as BGR; for code rgb it is swapped, for bgr copied; a 1-channel Mat goes out as mono; 4 channels
// as bgra/rgba.
std::string image_pixels(const cv::Mat& image, const ImageHeader& header);
// Header + rows for a Mat, with the pixel code chosen from the channels (3 -> rgb, 1 -> mono, 4 -> rgba).
ImageHeader header_for(const cv::Mat& image, int quantum = kDefaultQuantum);
std::string encode_image(const cv::Mat& image, int quantum = kDefaultQuantum);

// A Mat from header + pixel bytes (which must hold header.image_size bytes), honouring the row stride:
// rgb/bgr -> CV_8UC3 BGR, rgba/bgra -> CV_8UC4 BGRA, mono -> CV_8UC1, mo16 -> CV_16UC1, dec -> CV_32FC1.
cv::Mat image_to_mat(const ImageHeader& header, std::string_view pixels);
// A whole image payload (header then pixels), as a Port receives it.
cv::Mat decode_image(std::string_view payload, ImageHeader* header_out = nullptr);

}  // namespace cgpip::yarp
