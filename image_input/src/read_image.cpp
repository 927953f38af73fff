#include "cgpip/image_input/read_image.hpp"

#include <fstream>
#include <string>
#include <system_error>

#include <opencv2/imgcodecs.hpp>

namespace cgpip::image_input {

namespace fs = std::filesystem;

void check_image_header(const ImageHeader& h) {
  if (h.pages > kMaxImagePages)
    throw ImageFileError("a " + to_string(h.format) + " of more than " + std::to_string(kMaxImagePages) +
                         " pages (its header lists " + (h.pages > kMaxPagesRead ? "more than " : "") +
                         std::to_string(h.pages > kMaxPagesRead ? kMaxPagesRead : h.pages) + ")");
  if (h.pixels > kMaxImagePixels)
    throw ImageFileError(
        "its " + to_string(h.format) + " header declares " + std::to_string(h.width) + "x" + std::to_string(h.height) +
        (h.pages > 1 ? " (" + std::to_string(h.pages) + " pages, " + std::to_string(h.pixels) + " pixels in all)"
                     : "") +
        ", more than the " + std::to_string(kMaxImagePixels) + " pixels an image may have");
}

ImageHeader checked_image_header(std::span<const unsigned char> bytes) {
  const std::optional<ImageHeader> h = read_image_header(bytes);
  if (!h) throw ImageFileError("not a PNG, JPEG, BMP or TIFF image, or its header is cut short or malformed");
  check_image_header(*h);
  return *h;
}

std::vector<unsigned char> read_image_bytes(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw ImageFileError("file does not exist");
  if (!fs::is_regular_file(file, ec)) throw ImageFileError("not a regular file");
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) throw ImageFileError("cannot read its size: " + ec.message());
  if (size > kMaxImageFileBytes)
    throw ImageFileError(std::to_string(size >> 20) + " MiB, more than the " +
                         std::to_string(kMaxImageFileBytes >> 20) + " MiB an image file may have");
  std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
  std::ifstream in(file, std::ios::binary);
  // A file that grew since its size was read is read only as far as that size, so the bound holds.
  if (!in || !in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size())))
    throw ImageFileError("cannot read the file");
  checked_image_header(bytes);
  return bytes;
}

namespace {

cv::Mat decode_checked(std::span<const unsigned char> bytes, int flags) {
  cv::Mat image;
  try {
    // imdecode takes a Mat header over the bytes; it only reads them.
    const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<unsigned char*>(bytes.data()));
    image = cv::imdecode(buffer, flags);
  } catch (const cv::Exception& e) {
    throw ImageFileError(std::string("cannot decode image (corrupt or unsupported file): ") + e.what());
  }
  if (image.empty()) throw ImageFileError("cannot decode image (corrupt or unsupported file)");
  return image;
}

}  // namespace

cv::Mat decode_image(std::span<const unsigned char> bytes, int flags) {
  checked_image_header(bytes);
  return decode_checked(bytes, flags);
}

cv::Mat read_image_file(const fs::path& file, int flags) { return decode_checked(read_image_bytes(file), flags); }

}  // namespace cgpip::image_input
