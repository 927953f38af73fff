#pragma once
// Otsu's method on one input plane: the textbook automatic threshold, recomputed on every image, so unlike
// PlaneThreshold it follows each image's own brightness. Only the plane and the polarity are learnt.

#include <span>

#include <opencv2/core/mat.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/island/fitness.hpp"

namespace cgpip {

struct OtsuPlane {
  int plane = 0;
  bool inverted = false;  // foreground is pixel <= Otsu's threshold instead of pixel > it
  Confusion training;
};

// For each plane and polarity: per image, Otsu's threshold of that plane (the CV_32F plane, values 0..255,
// converted to 8 bit with saturation/rounding), foreground = pixel > threshold (or <= when inverted).
// Picks the plane+polarity with the best training MCC (summed confusion over all training images).
// Throws std::invalid_argument for an empty training set.
OtsuPlane fit_otsu_plane(std::span<const Sample> training);
// CV_8UC1 0/255, the threshold computed on s itself.
cv::Mat otsu_plane_mask(const OtsuPlane& detector, const Sample& s);
Confusion score_otsu_plane(const OtsuPlane& detector, std::span<const Sample> samples);

}  // namespace cgpip
