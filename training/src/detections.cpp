#include "cgpip/training/detections.hpp"

#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cgpip/codegen/overlay.hpp"
#include "cgpip/functions/ops.hpp"
#include "cgpip/genome/interpreter.hpp"

namespace cgpip {

cv::Mat detect(const Detector& detector, const Phenotype& program, const std::vector<cv::Mat>& planes) {
  return detector_result(detector, run_program(program, planes));
}

cv::Mat contact_sheet(const std::vector<std::pair<std::string, cv::Mat>>& images, int columns, int tile_width) {
  if (images.empty()) return {};
  int tile_height = 0;
  for (const auto& [name, image] : images)
    tile_height = std::max(tile_height, image.rows * tile_width / std::max(1, image.cols));
  const int label = 18;
  const int n = static_cast<int>(images.size());
  const int cols = std::min(columns, n), rows = (n + cols - 1) / cols;
  cv::Mat sheet(rows * (tile_height + label), cols * tile_width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int i = 0; i < n; ++i) {
    const auto& [name, image] = images[static_cast<std::size_t>(i)];
    cv::Mat bgr, scaled;
    if (image.channels() == 1)
      cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
    else
      bgr = image;
    const int h = image.rows * tile_width / std::max(1, image.cols);
    cv::resize(bgr, scaled, cv::Size(tile_width, std::max(1, h)), 0, 0, cv::INTER_AREA);
    const cv::Point origin((i % cols) * tile_width, (i / cols) * (tile_height + label));
    scaled.copyTo(sheet(cv::Rect(origin.x, origin.y + label, scaled.cols, scaled.rows)));
    cv::putText(sheet, name, origin + cv::Point(4, label - 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  return sheet;
}

namespace {

void write_png(const std::filesystem::path& file, const cv::Mat& image) {
  std::filesystem::create_directories(file.parent_path());
  if (!cv::imwrite(file.string(), image)) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace

void write_detection(const std::filesystem::path& dir, const std::string& name, const cv::Mat& frame,
                     const cv::Mat& mask, const cv::Mat& truth) {
  write_png(dir / "masks" / (name + ".png"), mask);
  write_png(dir / "overlays" / (name + ".png"),
            truth.empty() ? codegen::detection_overlay(frame, mask) : codegen::truth_overlay(frame, mask, truth));
}

void write_filtered(const std::filesystem::path& dir, const std::string& name, const cv::Mat& output) {
  write_png(dir / "outputs" / (name + ".png"), ops::saturate8(output));
}

}  // namespace cgpip
