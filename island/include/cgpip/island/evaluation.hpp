#pragma once
// What an evaluation of a program on a set of images gives (evaluator.hpp).

#include "cgpip/island/fitness.hpp"

namespace cgpip {

struct Evaluation {
  double fitness = 1.0;
  Confusion confusion;        // Type B, summed over the images, whatever the aggregate
  double mean_abs_error = 0;  // Type A
  // Stopped early: `fitness` is a lower bound above the bar, and the other fields count only the images seen.
  bool rejected = false;
};

}  // namespace cgpip
