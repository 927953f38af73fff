#pragma once
// The two fitness types of the spec ("Fitness"). Lower is better and 0 is perfect.
//   Type A (mae): mean absolute difference per pixel between the output saturated to 8 bit and the
//                 target image, over all pixels of all images.
//   Type B (mcc): 1 - |MCC| of the thresholded output (pixel > threshold is foreground) against the
//                 mask, with TP, FP, TN, FN summed over all images.

#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "cgpip/genome/fitness_type.hpp"  // FitnessType, to_string, parse_fitness_type

namespace cgpip {

struct Confusion {
  std::uint64_t tp = 0, fp = 0, tn = 0, fn = 0;

  Confusion& operator+=(const Confusion& o) {
    tp += o.tp, fp += o.fp, tn += o.tn, fn += o.fn;
    return *this;
  }
  std::uint64_t total() const { return tp + fp + tn + fn; }
  // 0 where the denominator is 0, as the spec says.
  double mcc() const;
  double accuracy() const;
  double precision() const;
  double recall() const;
  // The same counts with foreground and background of the prediction swapped.
  Confusion inverted() const { return {fn, tn, fp, tp}; }
};

// Pixels of `output` above `threshold` against `mask` (CV_8UC1, non-zero is foreground).
Confusion confusion(const cv::Mat& output, const cv::Mat& mask, double threshold);
// Confusion of a binary prediction (CV_8UC1, non-zero is foreground) against a mask.
Confusion confusion_of_masks(const cv::Mat& predicted, const cv::Mat& mask);

// Sum over pixels of |saturate8(output) - target8| (target8 is CV_8UC1).
double absolute_error_sum(const cv::Mat& output, const cv::Mat& target8);

inline double mcc_fitness(const Confusion& c) {
  const double m = c.mcc();
  return 1.0 - (m < 0 ? -m : m);
}

}  // namespace cgpip
