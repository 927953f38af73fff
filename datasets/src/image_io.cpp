#include "image_io.hpp"

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/datasets/planes.hpp"
#include "cgpip/image_input/read_image.hpp"

#include <opencv2/core/check.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <system_error>

namespace cgpip::detail {
namespace {

namespace fs = std::filesystem;

std::string lower_extension(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

[[noreturn]] void fail(const fs::path& file, const std::string& why) { throw DatasetError(file.string() + ": " + why); }

// The size in the header is checked before anything is decoded (read_image.hpp): a dataset that people share may
// hold a file of a few kilobytes that declares gigapixels. OpenCV's failures, by empty Mat or by exception, end here.
cv::Mat read_or_fail(const fs::path& file, int flags) {
  try {
    return image_input::read_image_file(file, flags);
  } catch (const image_input::ImageFileError& e) {
    fail(file, e.what());
  }
}

bool is_tiff(const fs::path& file) {
  const std::string ext = lower_extension(file);
  return ext == ".tif" || ext == ".tiff";
}

// A TIFF whose checked header lists more than one page; OpenCV 4.6 decodes pages only from a file, so it reads the
// file again.
std::vector<cv::Mat> read_tiff_pages(const fs::path& file) {
  std::vector<cv::Mat> pages;
  try {
    if (cv::imcount(file.string(), cv::IMREAD_UNCHANGED) <= 1) return {};
    if (!cv::imreadmulti(file.string(), pages, cv::IMREAD_UNCHANGED)) pages.clear();
  } catch (const cv::Exception& e) {
    fail(file, std::string("cannot decode multi-page TIFF: ") + e.what());
  }
  if (pages.size() <= 1) return {};
  for (std::size_t i = 1; i < pages.size(); ++i) {
    if (pages[i].size() != pages[0].size()) {
      fail(file, "TIFF page " + std::to_string(i) + " is " + size_text(pages[i].size()) + " but page 0 is " +
                     size_text(pages[0].size()));
    }
  }
  return pages;
}

cv::Mat to_8bit_or_fail(const fs::path& file, const cv::Mat& image) {
  try {
    return to_8bit_frame(image);
  } catch (const std::invalid_argument& e) {
    fail(file, e.what());
  }
}

}  // namespace

bool has_image_extension(const fs::path& file) {
  static constexpr std::array<const char*, 6> kExtensions{".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff"};
  const std::string ext = lower_extension(file);
  return std::any_of(kExtensions.begin(), kExtensions.end(), [&](const char* e) { return ext == e; });
}

InputImage read_input_image(const fs::path& file) {
  InputImage input;
  cv::Mat first;
  try {
    // Read and checked once (read_image.hpp); decoded from these bytes unless the file is a TIFF of many pages.
    const std::vector<unsigned char> bytes = image_input::read_image_bytes(file);
    if (is_tiff(file) && image_input::checked_image_header(bytes).pages > 1) input.pages = read_tiff_pages(file);
    first = input.pages.empty() ? image_input::decode_image(bytes, cv::IMREAD_UNCHANGED) : input.pages.front();
  } catch (const image_input::ImageFileError& e) {
    fail(file, e.what());
  }
  input.frame = to_8bit_or_fail(file, first).clone();
  for (const cv::Mat& page : input.pages) to_8bit_or_fail(file, page);  // reject unsupported page types early
  return input;
}

cv::Mat read_mask_file(const fs::path& file) {
  const cv::Mat raw = read_or_fail(file, cv::IMREAD_UNCHANGED);
  if (raw.channels() == 1) return raw;
  if (raw.channels() != 3 && raw.channels() != 4)
    fail(file, "mask has " + std::to_string(raw.channels()) + " channels");
  std::vector<cv::Mat> channels;
  cv::split(raw, channels);
  cv::Mat largest = cv::max(cv::max(channels[0], channels[1]), channels[2]);
  return largest;
}

cv::Mat read_target_image(const fs::path& file) {
  const cv::Mat grey = read_or_fail(file, cv::IMREAD_GRAYSCALE | cv::IMREAD_ANYDEPTH);
  cv::Mat target;
  switch (grey.depth()) {
    case CV_8U:
      grey.convertTo(target, CV_32F);
      break;
    case CV_16U:
      grey.convertTo(target, CV_32F, 255.0 / 65535.0);
      break;
    default:
      fail(file, "unsupported target image depth " + cv::typeToString(grey.type()));
  }
  return target;
}

std::string size_text(const cv::Size& size) { return std::to_string(size.width) + "x" + std::to_string(size.height); }

}  // namespace cgpip::detail
