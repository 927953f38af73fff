#include "cgpip/instances/match_instances.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace cgpip::instances {

double InstanceCounts::ap() const {
  const std::uint64_t all = true_positives + false_positives + false_negatives;
  return all == 0 ? 1.0 : double(true_positives) / double(all);
}

namespace {

void check_labels(const cv::Mat& labels, const char* which) {
  if (labels.type() != CV_32SC1) {
    throw std::invalid_argument(std::string("match_instances: the ") + which + " labels must be CV_32SC1, not " +
                                cv::typeToString(labels.type()));
  }
}

}  // namespace

InstanceCounts match_instances(const cv::Mat& predicted_labels, const cv::Mat& truth_labels, double iou_threshold) {
  check_labels(predicted_labels, "predicted");
  check_labels(truth_labels, "true");
  if (predicted_labels.size() != truth_labels.size()) {
    throw std::invalid_argument("match_instances: the predicted labels are " + std::to_string(predicted_labels.cols) +
                                "x" + std::to_string(predicted_labels.rows) + " but the true ones are " +
                                std::to_string(truth_labels.cols) + "x" + std::to_string(truth_labels.rows));
  }
  if (!(iou_threshold >= 0.0 && iou_threshold < 1.0)) {
    throw std::invalid_argument("match_instances: the IoU threshold must be in [0, 1), not " +
                                std::to_string(iou_threshold));
  }
  // One pass: how many pixels each (predicted, true) pair shares, 0 standing for the background on either side.
  std::unordered_map<std::uint64_t, std::uint64_t> pairs;
  for (int y = 0; y < truth_labels.rows; ++y) {
    const int* p = predicted_labels.ptr<int>(y);
    const int* t = truth_labels.ptr<int>(y);
    for (int x = 0; x < truth_labels.cols; ++x) {
      if (p[x] < 0 || t[x] < 0) {
        throw std::invalid_argument("match_instances: a negative label (" + std::to_string(std::min(p[x], t[x])) +
                                    ") at x " + std::to_string(x) + ", y " + std::to_string(y));
      }
      if (p[x] == 0 && t[x] == 0) continue;
      ++pairs[(std::uint64_t(p[x]) << 32) | std::uint64_t(t[x])];
    }
  }
  std::unordered_map<int, std::uint64_t> predicted_area, truth_area;
  for (const auto& [key, count] : pairs) {
    const int p = int(key >> 32), t = int(key & 0xffffffffu);
    if (p > 0) predicted_area[p] += count;
    if (t > 0) truth_area[t] += count;
  }
  // Candidate pairs, strongest first; ties by label so that the order never depends on the hash map's.
  std::vector<std::tuple<double, int, int>> candidates;
  for (const auto& [key, count] : pairs) {
    const int p = int(key >> 32), t = int(key & 0xffffffffu);
    if (p == 0 || t == 0) continue;
    const double iou = double(count) / double(predicted_area[p] + truth_area[t] - count);
    if (iou > iou_threshold) candidates.emplace_back(iou, p, t);
  }
  std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
    if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) > std::get<0>(b);
    return std::tie(std::get<1>(a), std::get<2>(a)) < std::tie(std::get<1>(b), std::get<2>(b));
  });
  std::unordered_set<int> matched_predicted, matched_truth;
  for (const auto& [iou, p, t] : candidates) {
    if (matched_predicted.count(p) || matched_truth.count(t)) continue;
    matched_predicted.insert(p);
    matched_truth.insert(t);
  }
  InstanceCounts counts;
  counts.truth = int(truth_area.size());
  counts.predicted = int(predicted_area.size());
  counts.true_positives = matched_predicted.size();
  counts.false_positives = std::uint64_t(counts.predicted) - counts.true_positives;
  counts.false_negatives = std::uint64_t(counts.truth) - counts.true_positives;
  return counts;
}

double mean_ap(std::span<const InstanceCounts> images) {
  if (images.empty()) throw std::invalid_argument("mean_ap: no images");
  double sum = 0;
  for (const InstanceCounts& c : images) sum += c.ap();
  return sum / double(images.size());
}

}  // namespace cgpip::instances
