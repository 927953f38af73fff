#pragma once
// Test images for the function tests.

#include <random>

#include <opencv2/core.hpp>

namespace cgpip::test {

inline cv::Mat random_image(std::mt19937& rng, int rows, int cols, float lo, float hi) {
  std::uniform_real_distribution<float> u(lo, hi);
  cv::Mat m(rows, cols, CV_32FC1);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m.at<float>(r, c) = u(rng);
  return m;
}

inline cv::Mat constant_image(int rows, int cols, float v) { return cv::Mat(rows, cols, CV_32FC1, cv::Scalar(v)); }

}  // namespace cgpip::test
