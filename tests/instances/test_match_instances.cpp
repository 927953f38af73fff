// The matched-instances score: the cases whose counts are known by hand, and random label images checked against
// a dense reference that computes every IoU.
#include "cgpip/instances/match_instances.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "support/error_message.hpp"

using cgpip::instances::InstanceCounts;
using cgpip::instances::match_instances;

namespace {

cv::Mat disks(const std::vector<cv::Point>& centres, int radius, cv::Size size = {200, 100}) {
  cv::Mat labels = cv::Mat::zeros(size, CV_32SC1);
  for (std::size_t i = 0; i < centres.size(); ++i) cv::circle(labels, centres[i], radius, int(i + 1), cv::FILLED);
  return labels;
}

// The dense reference: every predicted x true IoU from per-label pixel sets, then the pairs above the threshold
// (for a threshold of 0.5 or more no instance can have two).
std::uint64_t dense_true_positives(const cv::Mat& pred, const cv::Mat& truth, double threshold) {
  std::map<int, std::set<int>> p_pixels, t_pixels;
  for (int i = 0; i < int(pred.total()); ++i) {
    if (pred.at<int>(i)) p_pixels[pred.at<int>(i)].insert(i);
    if (truth.at<int>(i)) t_pixels[truth.at<int>(i)].insert(i);
  }
  std::uint64_t tp = 0;
  std::set<int> used_p, used_t;
  for (const auto& [p, ps] : p_pixels) {
    for (const auto& [t, ts] : t_pixels) {
      std::vector<int> both;
      std::set_intersection(ps.begin(), ps.end(), ts.begin(), ts.end(), std::back_inserter(both));
      const double iou = double(both.size()) / double(ps.size() + ts.size() - both.size());
      if (iou > threshold) {
        CHECK(used_p.insert(p).second);
        CHECK(used_t.insert(t).second);
        ++tp;
      }
    }
  }
  return tp;
}

// A small random label image: rectangles of random labels painted over each other, so instances overlap, touch,
// get cut in two and sometimes vanish.
cv::Mat random_labels(std::mt19937& rng, cv::Size size, int max_label) {
  cv::Mat labels = cv::Mat::zeros(size, CV_32SC1);
  std::uniform_int_distribution<int> count(0, 6), label(1, max_label), x(0, size.width - 1), y(0, size.height - 1),
      side(1, 8);
  for (int n = count(rng); n > 0; --n) {
    cv::rectangle(labels, cv::Rect(x(rng), y(rng), side(rng), side(rng)), label(rng), cv::FILLED);
  }
  return labels;
}

int distinct_labels(const cv::Mat& labels) {
  std::set<int> seen(labels.begin<int>(), labels.end<int>());
  seen.erase(0);
  return int(seen.size());
}

}  // namespace

TEST_CASE("a perfect prediction has AP 1, whatever its labels are called") {
  const cv::Mat truth = disks({{30, 50}, {90, 50}, {150, 50}}, 15);
  const InstanceCounts same = match_instances(truth, truth);
  CHECK(same == InstanceCounts{3, 0, 0, 3, 3});
  CHECK(same.ap() == 1.0);
  cv::Mat renamed = truth * 7;  // labels 7, 14, 21
  CHECK(match_instances(renamed, truth).ap() == 1.0);
}

TEST_CASE("a prediction shifted below IoU 0.5 is a false positive and a false negative") {
  const cv::Mat truth = disks({{50, 50}}, 15);
  // Two disks of radius 15 whose centres are 15 apart overlap in about 39% of a disk: IoU about 0.24.
  const InstanceCounts shifted = match_instances(disks({{65, 50}}, 15), truth);
  CHECK(shifted == InstanceCounts{0, 1, 1, 1, 1});
  CHECK(shifted.ap() == 0.0);
  // Shifted by 3 the IoU is about 0.78: found.
  CHECK(match_instances(disks({{53, 50}}, 15), truth).true_positives == 1);
  // A lower threshold accepts the far shift too.
  CHECK(match_instances(disks({{65, 50}}, 15), truth, 0.2).true_positives == 1);
}

TEST_CASE("empty against empty is AP 1, and an empty prediction of n objects is AP 0") {
  const cv::Mat empty = cv::Mat::zeros(40, 60, CV_32SC1);
  const InstanceCounts none = match_instances(empty, empty);
  CHECK(none == InstanceCounts{0, 0, 0, 0, 0});
  CHECK(none.ap() == 1.0);
  const cv::Mat truth = disks({{10, 10}, {30, 20}, {50, 30}}, 5, {60, 40});
  const InstanceCounts missed = match_instances(empty, truth);
  CHECK(missed == InstanceCounts{0, 0, 3, 3, 0});
  CHECK(missed.ap() == 0.0);
  CHECK(match_instances(truth, empty) == InstanceCounts{0, 3, 0, 0, 3});
}

TEST_CASE("two true instances predicted as one give one match only when one of them dominates") {
  for (int second_width : {4, 10, 16}) {
    INFO("second width " << second_width);
    cv::Mat truth = cv::Mat::zeros(20, 40, CV_32SC1);
    truth(cv::Rect(0, 0, 10, 20)).setTo(1);
    truth(cv::Rect(10, 0, second_width, 20)).setTo(2);
    const cv::Mat merged = (truth > 0) / 255;
    cv::Mat merged32;
    merged.convertTo(merged32, CV_32S);
    const InstanceCounts c = match_instances(merged32, truth);
    // The merged blob's IoU with truth 1 is 10 / (10 + w): above 0.5 only when w < 10, and with truth 2 likewise.
    CHECK(c.true_positives == (second_width == 10 ? 0u : 1u));
    CHECK(c.true_positives == dense_true_positives(merged32, truth, 0.5));
    CHECK(c.false_negatives == 2 - c.true_positives);
  }
}

TEST_CASE("on random label images the sparse matching agrees with the dense reference") {
  std::mt19937 rng(20180416);
  std::uniform_real_distribution<double> threshold(0.5, 0.95);
  for (int trial = 0; trial < 300; ++trial) {
    INFO("trial " << trial);
    const cv::Mat truth = random_labels(rng, {16, 12}, 9);
    cv::Mat pred = (trial % 3 == 0) ? truth.clone() : random_labels(rng, {16, 12}, 9);
    if (trial % 3 == 1) pred = cv::max(pred, truth);  // a prediction partly right
    const double t = trial % 2 ? 0.5 : threshold(rng);
    const InstanceCounts c = match_instances(pred, truth, t);
    CHECK(c.truth == distinct_labels(truth));
    CHECK(c.predicted == distinct_labels(pred));
    CHECK(c.true_positives == dense_true_positives(pred, truth, t));
    CHECK(c.true_positives + c.false_positives == std::uint64_t(c.predicted));
    CHECK(c.true_positives + c.false_negatives == std::uint64_t(c.truth));
    // Renaming the labels of either side by a permutation changes nothing.
    std::vector<int> permutation(10);
    std::iota(permutation.begin(), permutation.end(), 0);
    std::shuffle(permutation.begin() + 1, permutation.end(), rng);
    cv::Mat renamed = truth.clone();
    for (int& v : cv::Mat_<int>(renamed)) v = permutation[v];
    CHECK(match_instances(pred, renamed, t) == c);
    CHECK(match_instances(renamed, truth).ap() == 1.0);
  }
}

TEST_CASE("the mean AP averages the images, and the matching refuses what it cannot score") {
  const std::vector<InstanceCounts> images = {{1, 0, 0, 1, 1}, {1, 1, 2, 3, 2}, {0, 0, 0, 0, 0}};
  CHECK(cgpip::instances::mean_ap(images) == Approx((1.0 + 0.25 + 1.0) / 3));
  using cgpip::test::error_message;
  CHECK_THAT(error_message<std::invalid_argument>([] { cgpip::instances::mean_ap({}); }), Catch::Contains("no images"));
  const cv::Mat a = cv::Mat::zeros(10, 10, CV_32SC1);
  CHECK_THAT(error_message<std::invalid_argument>([&] { match_instances(cv::Mat::zeros(10, 10, CV_16UC1), a); }),
             Catch::Contains("CV_32SC1"));
  CHECK_THAT(error_message<std::invalid_argument>([&] { match_instances(a, cv::Mat::zeros(10, 11, CV_32SC1)); }),
             Catch::Contains("10x10") && Catch::Contains("11x10"));
  cv::Mat negative = a.clone();
  negative.at<int>(3, 4) = -1;
  CHECK_THAT(error_message<std::invalid_argument>([&] { match_instances(negative, a); }), Catch::Contains("negative"));
  CHECK_THAT(error_message<std::invalid_argument>([&] { match_instances(a, a, 1.0); }), Catch::Contains("threshold"));
  CHECK_THAT(error_message<std::invalid_argument>([&] { match_instances(a, a, std::nan("")); }),
             Catch::Contains("threshold"));
}
