#pragma once
// Small synthetic image sets for engine tests: random planes and a mask that a short program can find.

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "cgpip/datasets/dataset.hpp"

namespace cgpip::test {

// `count` samples of 7 random planes; the mask is where plane 2 (green) is above 150, with a blob drawn
// into the planes so the task has structure.
inline std::vector<Sample> synthetic_samples(int count, cv::Size size, std::uint64_t seed) {
  cv::RNG rng(seed);
  std::vector<Sample> out;
  for (int i = 0; i < count; ++i) {
    Sample s;
    s.name = std::to_string(i);
    for (int k = 0; k < 7; ++k) {
      cv::Mat p(size, CV_32FC1);
      rng.fill(p, cv::RNG::UNIFORM, 0, 140);
      s.planes.push_back(p);
    }
    const cv::Point centre(rng.uniform(0, size.width), rng.uniform(0, size.height));
    cv::circle(s.planes[2], centre, std::max(2, size.width / 6), cv::Scalar(220), cv::FILLED);
    s.target = s.planes[2] > 150;
    cv::Mat grey;
    s.planes[0].convertTo(grey, CV_8U);
    s.frame = grey;
    out.push_back(std::move(s));
  }
  return out;
}

// Discs on random planes: each disc an instance, drawn bright into plane 2; two of them touch, so their union mask
// is one blob where the truth has two objects.
inline std::vector<Sample> disc_samples(int count, std::uint64_t seed) {
  std::vector<Sample> out = synthetic_samples(count, {64, 48}, seed);
  for (int i = 0; i < count; ++i) {
    Sample& s = out[static_cast<std::size_t>(i)];
    s.planes[2].setTo(0);
    s.instances = cv::Mat::zeros(48, 64, CV_32SC1);
    const std::vector<cv::Point> centres = {{10 + i, 10}, {40, 12 + i}, {20, 34}, {29, 34}};  // the last two touch
    for (std::size_t k = 0; k < centres.size(); ++k) {
      cv::circle(s.planes[2], centres[k], 5, cv::Scalar(220), cv::FILLED);
      cv::circle(s.instances, centres[k], 5, cv::Scalar(static_cast<int>(k) + 1), cv::FILLED);
    }
    s.target = s.planes[2] > 150;
  }
  return out;
}

}  // namespace cgpip::test
