#include "cgpip/datasets/dataset.hpp"
#include "cgpip/datasets/planes.hpp"
#include "cgpip/image_input/read_image.hpp"
#include "image_io.hpp"

#include <opencv2/imgproc.hpp>

namespace cgpip {
namespace {

namespace fs = std::filesystem;
using detail::size_text;

cv::Mat resized(const cv::Mat& image, const std::optional<cv::Size>& size, int interpolation) {
  if (!size || image.size() == *size) return image;
  cv::Mat out;
  cv::resize(image, out, *size, 0, 0, interpolation);
  return out;
}

// Any non-zero value is foreground (CGP-IP.md "Fitness"), so a {0,1} mask or an anti-aliased one still works; the
// warnings only point out that the file may not mean what the user thinks.
cv::Mat binarise_mask(const fs::path& file, const cv::Mat& raw, std::vector<std::string>* warnings) {
  cv::Mat foreground;
  cv::compare(raw, 0, foreground, cv::CMP_NE);
  if (warnings) {
    double highest = 0;
    cv::minMaxLoc(raw, nullptr, &highest);
    cv::Mat other;
    cv::compare(raw, highest, other, cv::CMP_NE);
    if (cv::countNonZero(foreground & other) > 0) {
      warnings->push_back(file.string() +
                          ": mask is not binary (it holds values other than 0 and one single non-zero value); "
                          "non-zero is foreground");
    }
    if (cv::countNonZero(foreground) == 0) warnings->push_back(file.string() + ": mask has no foreground pixel");
  }
  return foreground;
}

cv::Mat read_target(const fs::path& file, TargetKind kind, std::vector<std::string>* warnings) {
  if (kind == TargetKind::image) return detail::read_target_image(file);
  return binarise_mask(file, detail::read_mask_file(file), warnings);
}

}  // namespace

Sample load_sample(const fs::path& image, const fs::path* target, TargetKind kind,
                   const std::optional<cv::Size>& resize, std::vector<std::string>* warnings) {
  if (resize && (resize->width <= 0 || resize->height <= 0 ||
                 std::uint64_t(resize->width) * std::uint64_t(resize->height) > image_input::kMaxImagePixels)) {
    throw DatasetError(image.string() + ": invalid resize " + size_text(*resize) + " (at most " +
                       std::to_string(image_input::kMaxImagePixels) + " pixels)");
  }
  Sample sample;
  sample.name = image.stem().string();
  sample.image_path = image;
  detail::InputImage input = detail::read_input_image(image);
  if (target) {
    sample.target = read_target(*target, kind, warnings);
    if (sample.target.size() != input.frame.size()) {
      throw DatasetError(target->string() + ": size mismatch: image " + image.string() + " is " +
                         size_text(input.frame.size()) + " but its " + (kind == TargetKind::mask ? "mask" : "target") +
                         " is " + size_text(sample.target.size()));
    }
    sample.target = resized(sample.target, resize, kind == TargetKind::mask ? cv::INTER_NEAREST : cv::INTER_AREA);
  }
  sample.frame = resized(input.frame, resize, cv::INTER_AREA);
  if (input.pages.empty()) {
    sample.planes = frame_to_planes(sample.frame);
  } else {
    for (const cv::Mat& page : input.pages)
      sample.planes.push_back(resized(page_to_plane(page), resize, cv::INTER_AREA));
  }
  return sample;
}

}  // namespace cgpip
