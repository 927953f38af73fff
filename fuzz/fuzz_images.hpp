#pragma once
// Small random images with a rectangle for a mask, as the harnesses and the seed writer need them: their
// content does not matter, only that they are valid 7-plane samples.

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/datasets/planes.hpp"

namespace cgpip::fuzz {

inline std::vector<Sample> random_samples(int count, cv::Size size, std::uint64_t seed) {
  std::vector<Sample> out;
  cv::RNG rng(seed);
  for (int i = 0; i < count; ++i) {
    Sample s;
    s.name = "s" + std::to_string(i);
    s.frame = cv::Mat(size, CV_8UC3);
    rng.fill(s.frame, cv::RNG::UNIFORM, 0, 255);
    s.planes = frame_to_planes(s.frame);
    s.target = cv::Mat::zeros(size, CV_8UC1);
    s.target(cv::Rect(size.width / 4, size.height / 4, size.width / 2, size.height / 2)).setTo(255);
    out.push_back(std::move(s));
  }
  return out;
}

// Two training images and one for validation.
inline Dataset random_dataset(cv::Size size, std::uint64_t seed) {
  Dataset d;
  d.name = "fuzz";
  d.kind = TargetKind::mask;
  d.train = random_samples(3, size, seed);
  d.validation.push_back(std::move(d.train.back()));
  d.train.pop_back();
  return d;
}

}  // namespace cgpip::fuzz
