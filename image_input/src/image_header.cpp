#include "cgpip/image_input/image_header.hpp"

#include <cstdint>
#include <cstring>
#include <utility>

namespace cgpip::image_input {

namespace {

using Bytes = std::span<const unsigned char>;

bool starts_with(Bytes b, std::initializer_list<unsigned char> prefix) {
  return b.size() >= prefix.size() && std::memcmp(b.data(), prefix.begin(), prefix.size()) == 0;
}

std::uint32_t be16(const unsigned char* p) { return std::uint32_t{p[0]} << 8 | p[1]; }
std::uint32_t be32(const unsigned char* p) { return be16(p) << 16 | be16(p + 2); }
std::uint32_t le16(const unsigned char* p) { return std::uint32_t{p[1]} << 8 | p[0]; }
std::uint32_t le32(const unsigned char* p) { return le16(p + 2) << 16 | le16(p); }

std::optional<ImageHeader> sized(ImageFormat format, std::uint32_t width, std::uint32_t height) {
  if (width == 0 || height == 0) return std::nullopt;
  return ImageHeader{format, width, height, 1, std::uint64_t{width} * height};
}

std::optional<ImageHeader> png(Bytes b) {
  // Signature, then the IHDR chunk: length, type, width, height (big-endian).
  if (b.size() < 24 || std::memcmp(b.data() + 12, "IHDR", 4) != 0) return std::nullopt;
  return sized(ImageFormat::png, be32(b.data() + 16), be32(b.data() + 20));
}

bool is_start_of_frame(unsigned char marker) {
  return marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
}

std::optional<ImageHeader> jpeg(Bytes b) {
  // After SOI, segments of 0xFF marker, then (for most) a big-endian length that counts itself. Each step moves
  // forward by at least two bytes, so the walk ends within the bytes.
  std::size_t at = 2;
  while (at + 4 <= b.size()) {
    if (b[at] != 0xFF) return std::nullopt;
    const unsigned char marker = b[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // TEM, RSTn: no length
      at += 2;
      continue;
    }
    if (marker == 0xD9 || marker == 0xDA) return std::nullopt;  // end of image, or scan data, before any frame
    const std::uint32_t length = be16(b.data() + at + 2);
    if (length < 2) return std::nullopt;
    if (is_start_of_frame(marker)) {
      // length, precision, height, width
      if (length < 7 || at + 9 > b.size()) return std::nullopt;
      return sized(ImageFormat::jpeg, be16(b.data() + at + 7), be16(b.data() + at + 5));
    }
    at += 2 + length;
  }
  return std::nullopt;
}

std::optional<ImageHeader> bmp(Bytes b) {
  // BITMAPFILEHEADER (14 bytes), then the DIB header, whose own size says which one it is.
  if (b.size() < 26) return std::nullopt;
  const std::uint32_t dib = le32(b.data() + 14);
  if (dib == 12) return sized(ImageFormat::bmp, le16(b.data() + 18), le16(b.data() + 20));
  if (dib < 16) return std::nullopt;
  // Signed: a negative height is a top-down bitmap of that many rows.
  const auto width = static_cast<std::int32_t>(le32(b.data() + 18));
  const auto height = static_cast<std::int32_t>(le32(b.data() + 22));
  if (width <= 0 || height == 0 || height == INT32_MIN) return std::nullopt;
  return sized(ImageFormat::bmp, static_cast<std::uint32_t>(width),
               static_cast<std::uint32_t>(height < 0 ? -height : height));
}

std::optional<ImageHeader> tiff(Bytes b) {
  const bool little = b[0] == 'I';
  const auto u16 = [&](std::size_t at) { return little ? le16(b.data() + at) : be16(b.data() + at); };
  const auto u32 = [&](std::size_t at) { return little ? le32(b.data() + at) : be32(b.data() + at); };
  if (b.size() < 8) return std::nullopt;
  ImageHeader h{ImageFormat::tiff, 0, 0, 0, 0};
  std::uint64_t ifd = u32(4);
  while (ifd != 0 && h.pages <= kMaxPagesRead) {
    if (ifd + 2 > b.size()) return std::nullopt;
    const std::uint32_t entries = u16(static_cast<std::size_t>(ifd));
    const std::uint64_t end = ifd + 2 + std::uint64_t{entries} * 12;
    if (end + 4 > b.size()) return std::nullopt;
    std::uint32_t width = 0, height = 0;
    int seen = 0;
    for (std::uint32_t e = 0; e < entries; ++e) {
      const auto at = static_cast<std::size_t>(ifd + 2 + std::uint64_t{e} * 12);
      const std::uint32_t tag = u16(at), type = u16(at + 2), count = u32(at + 4);
      if (tag == 274) {
        // Orientation: OpenCV turns an image stored transposed (5 to 8) upright, so it decodes height x width.
        // One SHORT, once, as for the size.
        if (count != 1 || type != 3 || (seen & 4)) return std::nullopt;
        seen |= 4;
        const std::uint32_t orientation = u16(at + 8);
        if (orientation >= 5 && orientation <= 8) seen |= 8;
        continue;
      }
      if (tag != 256 && tag != 257) continue;
      // ImageWidth and ImageLength: one SHORT or LONG each, held in the entry's value field. A directory that
      // names either twice, or in another form, is refused: which one a decoder takes is the decoder's choice.
      if (count != 1 || (type != 3 && type != 4) || (seen & (tag == 256 ? 1 : 2))) return std::nullopt;
      seen |= tag == 256 ? 1 : 2;
      (tag == 256 ? width : height) = type == 3 ? u16(at + 8) : u32(at + 8);
    }
    if (width == 0 || height == 0) return std::nullopt;
    if (seen & 8) std::swap(width, height);
    if (h.pages == 0) h.width = width, h.height = height;
    ++h.pages;
    const std::uint64_t page = std::uint64_t{width} * height;
    h.pixels = h.pixels > UINT64_MAX - page ? UINT64_MAX : h.pixels + page;  // 257 pages could overflow
    ifd = u32(static_cast<std::size_t>(end));
  }
  return h;
}

}  // namespace

std::optional<ImageHeader> read_image_header(std::span<const unsigned char> bytes) {
  if (starts_with(bytes, {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'})) return png(bytes);
  if (starts_with(bytes, {0xFF, 0xD8})) return jpeg(bytes);
  if (starts_with(bytes, {'B', 'M'})) return bmp(bytes);
  if (starts_with(bytes, {'I', 'I', 42, 0}) || starts_with(bytes, {'M', 'M', 0, 42})) return tiff(bytes);
  return std::nullopt;
}

std::string to_string(ImageFormat format) {
  switch (format) {
    case ImageFormat::png:
      return "PNG";
    case ImageFormat::jpeg:
      return "JPEG";
    case ImageFormat::bmp:
      return "BMP";
    case ImageFormat::tiff:
      return "TIFF";
  }
  return "?";
}

}  // namespace cgpip::image_input
