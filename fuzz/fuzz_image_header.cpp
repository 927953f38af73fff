// An image file that someone shared (a dataset's images, masks and labels16/, an image for `cgpip apply` or
// `cgpip deploy`, a shard's PNG from the network): its header read as cgpip reads it before decoding, then, when
// the header passes, decoded by OpenCV as cgpip decodes it. The bound holds only if OpenCV decodes no larger an
// image than the header declares, so a decoded size other than the header's is a finding, like a crash or a
// sanitizer report. Headers of more than 2^20 pixels are not decoded, to keep each input fast.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include <opencv2/imgcodecs.hpp>

#include "cgpip/image_input/image_header.hpp"
#include "cgpip/image_input/read_image.hpp"

using namespace cgpip::image_input;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const unsigned char> bytes(data, size);
  const std::optional<ImageHeader> h = read_image_header(bytes);
  if (!h || h->pixels > (std::uint64_t{1} << 20) || h->pages > kMaxImagePages) return 0;
  cv::Mat image;
  try {
    image = decode_image(bytes, cv::IMREAD_UNCHANGED);
  } catch (const ImageFileError&) {
    return 0;
  }
  // imdecode reads the first page of a TIFF, whose size the header reports first.
  if (static_cast<std::uint32_t>(image.cols) != h->width || static_cast<std::uint32_t>(image.rows) != h->height)
    std::abort();
  return 0;
}
