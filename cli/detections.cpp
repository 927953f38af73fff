#include "detections.hpp"

#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cgpip/functions/ops.hpp"
#include "cgpip/genome/interpreter.hpp"

namespace cgpip {

cv::Mat detect(const Phenotype& program, const std::vector<cv::Mat>& planes, bool inverted) {
  return ops::binarize(run_program(program, planes), program.threshold, inverted);
}

cv::Mat overlay(const cv::Mat& frame, const cv::Mat& mask) {
  cv::Mat bgr;
  if (frame.channels() == 1)
    cv::cvtColor(frame, bgr, cv::COLOR_GRAY2BGR);
  else
    bgr = frame.clone();
  cv::Mat red(bgr.size(), bgr.type(), cv::Scalar(0, 0, 255));
  cv::Mat tinted;
  cv::addWeighted(bgr, 0.45, red, 0.55, 0.0, tinted);
  tinted.copyTo(bgr, mask);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(bgr, contours, -1, cv::Scalar(0, 0, 255), 1, cv::LINE_8);
  return bgr;
}

namespace {

void write_png(const std::filesystem::path& file, const cv::Mat& image) {
  std::filesystem::create_directories(file.parent_path());
  if (!cv::imwrite(file.string(), image)) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace

void write_detection(const std::filesystem::path& dir, const std::string& name, const cv::Mat& frame,
                     const cv::Mat& mask) {
  write_png(dir / "masks" / (name + ".png"), mask);
  write_png(dir / "overlays" / (name + ".png"), overlay(frame, mask));
}

void write_filtered(const std::filesystem::path& dir, const std::string& name, const cv::Mat& output) {
  write_png(dir / "outputs" / (name + ".png"), ops::saturate8(output));
}

}  // namespace cgpip
