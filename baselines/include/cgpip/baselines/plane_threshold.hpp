#pragma once
// The simplest detector a sceptical engineer tries first: one input plane and one global threshold,
// both chosen on the training images for the best |MCC| (either polarity, as CGP-IP's fitness allows).

#include <span>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/island/fitness.hpp"

namespace cgpip {

struct PlaneThreshold {
  int plane = 0;
  int threshold = 0;      // foreground is pixel > threshold (planes hold whole numbers 0..255)
  bool inverted = false;  // foreground is pixel <= threshold
  Confusion training;
};

PlaneThreshold fit_plane_threshold(std::span<const Sample> training);
Confusion score_plane_threshold(const PlaneThreshold& detector, std::span<const Sample> samples);

}  // namespace cgpip
