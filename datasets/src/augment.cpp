#include "cgpip/datasets/augment.hpp"

#include <opencv2/core.hpp>

#include "cgpip/datasets/planes.hpp"

namespace cgpip {

namespace {

// v' = gain·(v − 128) + 128 + shift + noise, as float, for any number of channels.
cv::Mat changed(const cv::Mat& image, const PhotometricChange& c, cv::RNG& rng) {
  cv::Mat f;
  image.convertTo(f, CV_32F, c.gain, 128.0 * (1.0 - c.gain) + c.shift);
  if (c.noise_sigma > 0) {
    cv::Mat noise(f.size(), f.type());
    rng.fill(noise, cv::RNG::NORMAL, 0.0, c.noise_sigma);
    f += noise;
  }
  return f;
}

}  // namespace

Sample photometric_copy(const Sample& s, const PhotometricChange& c, const std::string& suffix) {
  Sample out;
  out.name = s.name + "~" + suffix;
  out.image_path = s.image_path;
  out.target = s.target;
  out.instances = s.instances;  // lighting moves no object
  cv::RNG rng(c.noise_seed);
  if (!s.frame.empty() && s.planes.size() == static_cast<std::size_t>(kColourPlanes)) {
    changed(s.frame, c, rng).convertTo(out.frame, s.frame.depth());  // rounds and saturates
    out.planes = frame_to_planes(out.frame);
    return out;
  }
  for (const cv::Mat& p : s.planes) {
    cv::Mat q = changed(p, c, rng);
    cv::min(cv::max(q, 0.0), 255.0, q);
    out.planes.push_back(q);
  }
  return out;
}

Sample mirrored_copy(const Sample& s, Mirror mirror, const std::string& suffix) {
  const int code = mirror == Mirror::left_right ? 1 : mirror == Mirror::up_down ? 0 : -1;  // cv::flip's codes
  const auto flipped = [code](const cv::Mat& m) {
    cv::Mat out;
    if (!m.empty()) cv::flip(m, out, code);
    return out;
  };
  Sample out;
  out.name = s.name + "~" + suffix;
  out.image_path = s.image_path;
  out.frame = flipped(s.frame);
  for (const cv::Mat& p : s.planes) out.planes.push_back(flipped(p));
  out.target = flipped(s.target);
  out.instances = flipped(s.instances);
  return out;
}

}  // namespace cgpip
