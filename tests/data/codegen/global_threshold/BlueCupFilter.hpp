// BlueCupFilter: an object detector evolved by cgpip (Cartesian Genetic Programming for Image Processing)
// and exported by `cgpip export`.
//
// From best.json; a fixed test genome.
//
// It depends only on OpenCV (core, imgproc) and on cgpip_ops.hpp, written next to it: the very functions
// cgpip trained it with, so it computes the same pixels. C++17.

#pragma once

#include <vector>

#include <opencv2/core.hpp>

class BlueCupFilter {
 public:
  // The input planes, in this order: grey, red, green, blue, hue, saturation, value (CV_32FC1, 0..255).
  static constexpr int kPlaneCount = 7;
  // Bit k is set when the program reads plane k (grey, red); the others may be left empty.
  static constexpr unsigned kUsedPlanes = 0x03u;
  // A pixel belongs to the object when the output is above kThreshold (with kInverse: at or below it),
  // compared exactly as a double, as in training.
  static constexpr double kThreshold = 101.75;
  static constexpr bool kInverse = true;

  // The object mask (CV_8UC1: object 255, background 0) of a BGR frame (CV_8UC3;
  // CV_8UC1 grey and CV_8UC4 BGRA frames are accepted too).
  static cv::Mat apply(const cv::Mat& frame);
  // The same from planes built already (kPlaneCount CV_32FC1 images of one size).
  static cv::Mat applyPlanes(const std::vector<cv::Mat>& planes);
  // The program's output before the threshold (CV_32FC1).
  static cv::Mat output(const std::vector<cv::Mat>& planes);
  // The planes of a frame, computed exactly as cgpip computed them in training. Only the planes whose
  // bit is set in `which` are filled; the others are left empty.
  static std::vector<cv::Mat> planesFromFrame(const cv::Mat& frame, unsigned which = 0x7fu);

 private:
  // Throws std::invalid_argument unless every plane the program reads is a CV_32FC1 image of one size.
  static void checkPlanes(const std::vector<cv::Mat>& planes);
};
