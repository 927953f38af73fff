#pragma once
// The matched-instances score of a segmentation: how many objects it found whole, as the 2018 Data Science Bowl,
// Kartezio and the cell-segmentation literature report it (docs/references.md). A pixel score such as MCC cannot
// tell two touching nuclei found as one blob from two found apart; this score can.

#include <cstdint>
#include <span>

#include <opencv2/core/mat.hpp>

namespace cgpip::instances {

// One image's matching. A predicted instance and a true one match when their IoU exceeds the threshold; each
// instance matches at most one other.
struct InstanceCounts {
  std::uint64_t true_positives = 0;   // matched pairs
  std::uint64_t false_positives = 0;  // predicted instances matched to nothing
  std::uint64_t false_negatives = 0;  // true instances matched to nothing
  int truth = 0;                      // distinct non-zero labels of the truth
  int predicted = 0;                  // distinct non-zero labels of the prediction

  // "AP at IoU 0.5" as Kartezio reports it for one image: TP / (TP + FP + FN) at a threshold of 0.5, the 2018 Data
  // Science Bowl's score at one threshold (its leaderboard also averaged it over thresholds 0.5 to 0.95). It is 1
  // when both images are empty (nothing to find, nothing found) and 0 when only one is.
  double ap() const;
  bool operator==(const InstanceCounts&) const = default;
};

// predicted_labels, truth_labels: CV_32SC1 of one size, 0 background, any positive value an instance (labels need
// not be contiguous). A pair matches when IoU > iou_threshold; for a threshold of 0.5 or more at most one pair per
// instance can (an IoU above 0.5 needs more than half of both), and below 0.5 the pairs are taken greedily by
// decreasing IoU (ties by label), so the matching stays one-to-one and deterministic.
// The IoUs come from a sparse count of the (predicted, true) label pairs met in one pass over the pixels, never a
// dense predicted x true matrix: a mask of noise with 100 000 components costs time linear in its pixels.
// Throws std::invalid_argument for images of other types or sizes, negative labels, or a threshold outside [0, 1).
InstanceCounts match_instances(const cv::Mat& predicted_labels, const cv::Mat& truth_labels,
                               double iou_threshold = 0.5);

// A data set's figure: the mean over its images of each image's ap(), as DSB2018 and Kartezio average it (not
// the pooled TP / (TP + FP + FN) of all images, which would let the crowded images outweigh the sparse ones).
// Throws std::invalid_argument for no images.
double mean_ap(std::span<const InstanceCounts> images);

}  // namespace cgpip::instances
