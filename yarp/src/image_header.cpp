#include "cgpip/yarp/image_header.hpp"

#include <cstring>

namespace cgpip::yarp {

namespace {
void expect(std::int32_t got, std::int32_t want, const char* field) {
  if (got != want)
    throw ProtocolError(std::string("image header: ") + field + " is " + std::to_string(got) + ", expected " +
                        std::to_string(want));
}

// Copies rows between two strided buffers, optionally reversing the channel order of 3/4-channel pixels.
void copy_rows(const unsigned char* src, std::size_t src_stride, unsigned char* dst, std::size_t dst_stride, int width,
               int height, int depth, bool swap_rb, bool flip) {
  const std::size_t row_bytes = static_cast<std::size_t>(width) * static_cast<std::size_t>(depth);
  for (int y = 0; y < height; ++y) {
    const unsigned char* s = src + static_cast<std::size_t>(flip ? height - 1 - y : y) * src_stride;
    unsigned char* d = dst + static_cast<std::size_t>(y) * dst_stride;
    if (!swap_rb) {
      std::memcpy(d, s, row_bytes);
      continue;
    }
    for (int x = 0; x < width; ++x, s += depth, d += depth) {
      d[0] = s[2];
      d[1] = s[1];
      d[2] = s[0];
      if (depth == 4) d[3] = s[3];
    }
  }
}
}  // namespace

int pixel_depth(Vocab code) {
  if (code == pixel::rgb || code == pixel::bgr) return 3;
  if (code == pixel::rgba || code == pixel::bgra || code == pixel::mono_float) return 4;
  if (code == pixel::mono) return 1;
  if (code == pixel::mono16) return 2;
  return 0;
}

std::int32_t ImageHeader::row_stride() const {
  const std::int64_t row = std::int64_t{width} * depth;
  const std::int64_t q = quantum > 0 ? quantum : 1;
  return static_cast<std::int32_t>((row + q - 1) / q * q);
}

ImageHeader ImageHeader::make(Vocab code, int width, int height, int quantum) {
  ImageHeader h;
  h.pixel_code = code;
  h.depth = pixel_depth(code);
  if (h.depth == 0) throw ProtocolError("image: unknown pixel code [" + vocab_text(code) + "]");
  if (width < 0 || height < 0 || width > kMaxImageSide || height > kMaxImageSide || quantum <= 0 || quantum > 4096)
    throw ProtocolError("image: bad geometry " + std::to_string(width) + "x" + std::to_string(height) + " quantum " +
                        std::to_string(quantum));
  h.width = width;
  h.height = height;
  h.quantum = quantum;
  h.image_size = h.row_stride() * height;
  return h;
}

std::string ImageHeader::encode() const {
  std::string out;
  out.reserve(kImageHeaderBytes);
  put_int32(out, tag::list);
  put_int32(out, 4);
  put_int32(out, tag::vocab32);
  put_int32(out, static_cast<std::int32_t>(vocab("mat").code));
  put_int32(out, tag::vocab32);
  put_int32(out, static_cast<std::int32_t>(pixel_code.code));
  put_int32(out, tag::list | tag::int32);
  put_int32(out, 5);
  put_int32(out, depth);
  put_int32(out, image_size);
  put_int32(out, (quantum & 0xFFFF) | (top_is_low_flag << 16));
  put_int32(out, width);
  put_int32(out, height);
  put_int32(out, tag::blob);
  put_int32(out, image_size);
  return out;
}

ImageHeader ImageHeader::read_from(ByteSource& in) {
  std::int32_t f[15];
  for (auto& x : f) x = in.read_int32("image header");
  expect(f[0], tag::list, "list tag");
  expect(f[1], 4, "list length");
  expect(f[2], tag::vocab32, "name tag");
  expect(f[3], static_cast<std::int32_t>(vocab("mat").code), "name vocab (mat)");
  expect(f[4], tag::vocab32, "pixel code tag");
  expect(f[6], tag::list | tag::int32, "geometry list tag");
  expect(f[7], 5, "geometry list length");
  expect(f[13], tag::blob, "blob tag");
  ImageHeader h;
  h.pixel_code = Vocab{static_cast<std::uint32_t>(f[5])};
  h.depth = f[8];
  h.image_size = f[9];
  h.quantum = f[10] & 0xFFFF;
  h.top_is_low_flag = (f[10] >> 16) & 0xFFFF;
  h.width = f[11];
  h.height = f[12];
  if (h.width < 0 || h.height < 0 || h.width > kMaxImageSide || h.height > kMaxImageSide)
    throw ProtocolError("image header: absurd size " + std::to_string(h.width) + "x" + std::to_string(h.height));
  if (h.depth <= 0 || h.depth > 16) throw ProtocolError("image header: absurd depth " + std::to_string(h.depth));
  if (h.quantum <= 0) h.quantum = 1;  // YARP treats 0 as unpadded
  const int known = pixel_depth(h.pixel_code);
  if (known != 0 && known != h.depth)
    throw ProtocolError("image header: pixel code [" + vocab_text(h.pixel_code) + "] has depth " +
                        std::to_string(known) + ", header says " + std::to_string(h.depth));
  if (std::int64_t{h.row_stride()} * h.height != h.image_size)
    throw ProtocolError("image header: imgSize " + std::to_string(h.image_size) + " is not stride " +
                        std::to_string(h.row_stride()) + " x height " + std::to_string(h.height));
  expect(f[14], h.image_size, "blob length");
  if (h.image_size > kMaxImageBytes) throw ProtocolError("image header: image too large");
  return h;
}

ImageHeader ImageHeader::decode(std::string_view bytes60) {
  if (bytes60.size() < kImageHeaderBytes)
    throw ProtocolError("image header: " + std::to_string(bytes60.size()) + " bytes, needs 60");
  MemorySource in(bytes60.substr(0, kImageHeaderBytes));
  return read_from(in);
}

ImageHeader header_for(const cv::Mat& image, int quantum) {
  Vocab code;
  switch (image.type()) {
    case CV_8UC3:
      code = pixel::rgb;
      break;
    case CV_8UC1:
      code = pixel::mono;
      break;
    case CV_8UC4:
      code = pixel::rgba;
      break;
    case CV_16UC1:
      code = pixel::mono16;
      break;
    case CV_32FC1:
      code = pixel::mono_float;
      break;
    default:
      throw ProtocolError("image: no YARP pixel code for this cv::Mat type");
  }
  return ImageHeader::make(code, image.cols, image.rows, quantum);
}

std::string image_pixels(const cv::Mat& image, const ImageHeader& h) {
  if (image.cols != h.width || image.rows != h.height || static_cast<int>(image.elemSize()) != h.depth)
    throw ProtocolError("image: cv::Mat does not match the header geometry");
  const bool swap = h.pixel_code == pixel::rgb || h.pixel_code == pixel::rgba;  // Mat is BGR(A)
  std::string out(static_cast<std::size_t>(h.image_size), '\0');
  copy_rows(image.data, image.step[0], reinterpret_cast<unsigned char*>(out.data()),
            static_cast<std::size_t>(h.row_stride()), h.width, h.height, h.depth, swap, false);
  return out;
}

std::string encode_image(const cv::Mat& image, int quantum) {
  const ImageHeader h = header_for(image, quantum);
  return h.encode() + image_pixels(image, h);
}

cv::Mat image_to_mat(const ImageHeader& h, std::string_view pixels) {
  if (pixels.size() < static_cast<std::size_t>(h.image_size))
    throw ProtocolError("image: " + std::to_string(pixels.size()) + " pixel bytes, header says " +
                        std::to_string(h.image_size));
  int type;
  bool swap = false;
  if (h.pixel_code == pixel::rgb || h.pixel_code == pixel::bgr) {
    type = CV_8UC3;
    swap = h.pixel_code == pixel::rgb;
  } else if (h.pixel_code == pixel::rgba || h.pixel_code == pixel::bgra) {
    type = CV_8UC4;
    swap = h.pixel_code == pixel::rgba;
  } else if (h.pixel_code == pixel::mono) {
    type = CV_8UC1;
  } else if (h.pixel_code == pixel::mono16) {
    type = CV_16UC1;
  } else if (h.pixel_code == pixel::mono_float) {
    type = CV_32FC1;
  } else {
    throw ProtocolError("image: unsupported pixel code [" + vocab_text(h.pixel_code) + "]");
  }
  cv::Mat m(h.height, h.width, type);
  copy_rows(reinterpret_cast<const unsigned char*>(pixels.data()), static_cast<std::size_t>(h.row_stride()), m.data,
            m.step[0], h.width, h.height, h.depth, swap, h.top_is_low_flag != 0);
  return m;
}

cv::Mat decode_image(std::string_view payload, ImageHeader* header_out) {
  const ImageHeader h = ImageHeader::decode(payload);
  if (header_out) *header_out = h;
  return image_to_mat(h, payload.substr(kImageHeaderBytes));
}

}  // namespace cgpip::yarp
