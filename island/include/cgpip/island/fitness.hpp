#pragma once
// The two fitness types of the spec ("Fitness"). Lower is better and 0 is perfect.
//   Type A (mae): mean absolute difference per pixel between the output saturated to 8 bit and the
//                 target image, over all pixels of all images.
//   Type B (mcc): 1 - |MCC| of the thresholded output (pixel > threshold is foreground) against the
//                 mask, with TP, FP, TN, FN summed over all images.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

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
  bool operator==(const Confusion&) const = default;
};

// How a Type B fitness adds up the images.
//   pooled     the spec: one MCC of TP, FP, TN, FN summed over all images, so an image counts by its pixels and a
//              program may miss the object wherever it is small;
//   per_image  1 - |mean of each image's MCC|: every image counts alike, so a program must find the object in each
//              (Kartezio's fitness is such a mean). The sign is kept per image, so one polarity serves them all;
//   ap50       1 - the mean over the images of AP at IoU 0.5 (match_instances.hpp) of the mask's connected
//              components against the images' instance labels: a fitness for counting objects, which a pixel
//              score cannot tell from one blob over touching ones. The polarity is the pooled MCC's, as the rest of
//              cgpip flips a detector (scores_of), so the objects scored are the ones the detector reports.
enum class MccAggregate { pooled, per_image, ap50 };

// "pooled", "per-image" or "ap50", as job settings and reports write it; parse_mcc_aggregate reads those back, and
// nothing else.
inline std::string_view to_string(MccAggregate a) {
  return a == MccAggregate::per_image ? "per-image" : a == MccAggregate::ap50 ? "ap50" : "pooled";
}
inline std::optional<MccAggregate> parse_mcc_aggregate(std::string_view name) {
  if (name == "pooled") return MccAggregate::pooled;
  if (name == "per-image") return MccAggregate::per_image;
  if (name == "ap50") return MccAggregate::ap50;
  return std::nullopt;
}

// The lowest per-image fitness that `remaining` more images can bring, with `mcc_sum` the sum of the signed MCCs
// counted so far over `count` images in all: each image still to count adds at most 1 in magnitude.
inline double lowest_per_image_fitness(double mcc_sum, std::size_t remaining, std::size_t count) {
  const double reach = (mcc_sum < 0 ? -mcc_sum : mcc_sum) + static_cast<double>(remaining);
  return 1.0 - reach / static_cast<double>(count);
}

// Pixels of `output` above `threshold` against `mask` (CV_8UC1, non-zero is foreground).
Confusion confusion(const cv::Mat& output, const cv::Mat& mask, double threshold);
// A mask made ready for counting many outputs against it: 1 per foreground pixel in int32 lanes, which the
// counting loop reads alongside the output's floats so that it vectorises, and the mask's foreground count.
struct CountingMask {
  cv::Mat ones;  // CV_32SC1, continuous
  std::uint64_t foreground = 0;
};
CountingMask counting_mask(const cv::Mat& mask);
// The same counts as confusion(output, mask, threshold) with the mask it was made from.
Confusion confusion(const cv::Mat& output, const CountingMask& mask, double threshold);

// Confusion of a binary prediction (CV_8UC1, non-zero is foreground) against a mask.
Confusion confusion_of_masks(const cv::Mat& predicted, const cv::Mat& mask);

// Sum over pixels of |saturate8(output) - target8| (target8 is CV_8UC1).
double absolute_error_sum(const cv::Mat& output, const cv::Mat& target8);

inline double mcc_fitness(const Confusion& c) {
  const double m = c.mcc();
  return 1.0 - (m < 0 ? -m : m);
}

// The lowest Type B fitness that the images still to count can bring: `c` is counted so far, and the masks still
// to count hold `foreground` and `background` more pixels. With the mask's totals fixed, MCC = (tp·N − fp·P) /
// sqrt(P·N·Q·(P+N−Q)) (Q = tp + fp) rises with tp and falls with fp everywhere (the root's change never outweighs
// the numerator's), so the most and the least MCC any completion can reach are all the rest right and all the
// rest wrong; the better of their magnitudes bounds 1 − |MCC| from below.
double lowest_mcc_fitness(const Confusion& c, std::uint64_t foreground, std::uint64_t background);

}  // namespace cgpip
