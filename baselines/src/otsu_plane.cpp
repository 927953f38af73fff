#include "cgpip/baselines/otsu_plane.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace cgpip {

namespace {

// Pixel > Otsu's threshold of this image's plane k.
cv::Mat otsu_foreground(const Sample& s, std::size_t k) {
  if (k >= s.planes.size()) throw std::invalid_argument("otsu baseline: sample " + s.name + " lacks the plane");
  cv::Mat plane8, mask;
  s.planes[k].convertTo(plane8, CV_8U);  // rounds and saturates, as the fitness does for 8-bit output
  cv::threshold(plane8, mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  return mask;
}

}  // namespace

OtsuPlane fit_otsu_plane(std::span<const Sample> training) {
  if (training.empty()) throw std::invalid_argument("otsu baseline: no training images");
  OtsuPlane best;
  double best_score = -1;
  for (std::size_t k = 0; k < training.front().planes.size(); ++k) {
    Confusion c;
    for (const Sample& s : training) c += confusion_of_masks(otsu_foreground(s, k), s.target);
    // The inverted polarity's MCC is exactly -MCC, so one count serves both.
    const double m = c.mcc();
    if (std::abs(m) > best_score) {
      best_score = std::abs(m);
      best.plane = static_cast<int>(k);
      best.inverted = m < 0;
      best.training = m < 0 ? c.inverted() : c;
    }
  }
  return best;
}

cv::Mat otsu_plane_mask(const OtsuPlane& d, const Sample& s) {
  cv::Mat mask = otsu_foreground(s, static_cast<std::size_t>(d.plane));
  if (d.inverted) cv::bitwise_not(mask, mask);
  return mask;
}

Confusion score_otsu_plane(const OtsuPlane& d, std::span<const Sample> samples) {
  Confusion total;
  for (const Sample& s : samples) total += confusion_of_masks(otsu_plane_mask(d, s), s.target);
  return total;
}

}  // namespace cgpip
