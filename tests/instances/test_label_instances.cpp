// Splitting a mask into instances: the two methods on shapes whose right answer is known, the refusals, and the
// promise that every mask pixel ends in exactly one instance.
#include "cgpip/instances/label_instances.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <random>
#include <set>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "cgpip/instances/match_instances.hpp"
#include "support/error_message.hpp"

using cgpip::instances::InstanceMethod;
using cgpip::instances::label_instances;

namespace {

// Disks of radius 20 and 17 whose centres are 30 apart: one blob with a neck about 22 pixels wide at x = 57, so the
// smaller disk's peak rises about 6 pixels above the saddle, more than the marker rule's 2. Unequal on purpose:
// equal peaks are both kept by any h-maxima rule, however large h is, and would not test it.
cv::Mat two_overlapping_disks() {
  cv::Mat mask = cv::Mat::zeros(100, 120, CV_8UC1);
  cv::circle(mask, {40, 50}, 20, 255, cv::FILLED);
  cv::circle(mask, {70, 50}, 17, 255, cv::FILLED);
  return mask;
}

int instance_count(const cv::Mat& labels) {
  double max = 0;
  cv::minMaxLoc(labels, nullptr, &max);
  return int(max);
}

// Labels 1..n each present, 0 exactly off the mask.
void check_partition(const cv::Mat& labels, const cv::Mat& mask) {
  REQUIRE(labels.type() == CV_32SC1);
  REQUIRE(labels.size() == mask.size());
  CHECK(cv::countNonZero((labels > 0) != (mask > 0)) == 0);
  std::set<int> seen;
  for (int y = 0; y < labels.rows; ++y) {
    for (int x = 0; x < labels.cols; ++x) seen.insert(labels.at<int>(y, x));
  }
  seen.erase(0);
  CHECK(int(seen.size()) == instance_count(labels));
  if (!seen.empty()) CHECK(*seen.begin() == 1);
}

}  // namespace

TEST_CASE("the methods' names round-trip and nothing else parses") {
  for (InstanceMethod m : {InstanceMethod::components, InstanceMethod::watershed}) {
    CHECK(cgpip::instances::parse_instance_method(cgpip::instances::to_string(m)) == m);
  }
  CHECK(cgpip::instances::to_string(InstanceMethod::components) == "components");
  CHECK(cgpip::instances::to_string(InstanceMethod::watershed) == "watershed");
  CHECK_FALSE(cgpip::instances::parse_instance_method("Watershed").has_value());
  CHECK_FALSE(cgpip::instances::parse_instance_method("").has_value());
}

TEST_CASE("two overlapping disks are one component and two watershed instances") {
  const cv::Mat mask = two_overlapping_disks();
  const cv::Mat components = label_instances(mask, InstanceMethod::components);
  const cv::Mat watershed = label_instances(mask, InstanceMethod::watershed);
  check_partition(components, mask);
  check_partition(watershed, mask);
  CHECK(instance_count(components) == 1);
  REQUIRE(instance_count(watershed) == 2);
  // Split at the neck: each centre in its own instance, the boundary between them.
  CHECK(watershed.at<int>(50, 40) != watershed.at<int>(50, 70));
  CHECK(watershed.at<int>(50, 52) == watershed.at<int>(50, 40));
  CHECK(watershed.at<int>(50, 60) == watershed.at<int>(50, 70));
  // Against the two disks drawn apart, the split finds both.
  cv::Mat truth = cv::Mat::zeros(mask.size(), CV_32SC1);
  cv::circle(truth, {40, 50}, 20, 1, cv::FILLED);
  cv::circle(truth, {70, 50}, 17, 2, cv::FILLED);
  const auto split = cgpip::instances::match_instances(watershed, truth);
  CHECK(split.true_positives == 2);
  CHECK(cgpip::instances::match_instances(components, truth).ap() < split.ap());
}

TEST_CASE(
    "instances: the watershed keeps a round blob, a bar and a tiny speck whole, and the same mask gives the same "
    "labels") {
  cv::Mat mask = cv::Mat::zeros(80, 160, CV_8UC1);
  cv::circle(mask, {30, 40}, 18, 255, cv::FILLED);
  cv::rectangle(mask, cv::Rect(70, 30, 60, 20), 255, cv::FILLED);
  mask.at<uchar>(5, 150) = 255;  // a speck whose distance peak is below the marker dynamic
  cv::ellipse(mask, {100, 68}, {25, 6}, 10, 0, 360, 255, cv::FILLED);
  const cv::Mat a = label_instances(mask, InstanceMethod::watershed);
  check_partition(a, mask);
  CHECK(instance_count(a) == 4);
  CHECK(cv::countNonZero(a != label_instances(mask, InstanceMethod::watershed)) == 0);
}

TEST_CASE("given the program's output, the watershed splits where the output dips") {
  const cv::Mat mask = two_overlapping_disks();
  // The output is high on the object and dips along x = 62, right of the distance's neck at x = 57.
  cv::Mat output(mask.size(), CV_32FC1, cv::Scalar(200.0f));
  output.col(62).setTo(0.0f);
  const cv::Mat shape = label_instances(mask, InstanceMethod::watershed);
  const cv::Mat guided = label_instances(mask, InstanceMethod::watershed, output);
  check_partition(guided, mask);
  REQUIRE(instance_count(guided) == 2);
  CHECK(shape.at<int>(50, 60) == shape.at<int>(50, 70));    // by shape: right of the neck
  CHECK(guided.at<int>(50, 60) == guided.at<int>(50, 40));  // by the output: left of the dip
  CHECK(guided.at<int>(50, 64) == guided.at<int>(50, 70));
  cv::Mat output8;
  output.convertTo(output8, CV_8U);
  CHECK(cv::countNonZero(label_instances(mask, InstanceMethod::watershed, output8) != guided) == 0);
  // NaN in an evolved program's output floods last instead of breaking the order.
  output.at<float>(50, 45) = std::numeric_limits<float>::quiet_NaN();
  check_partition(label_instances(mask, InstanceMethod::watershed, output), mask);
}

TEST_CASE("an empty mask has no instances") {
  const cv::Mat mask = cv::Mat::zeros(30, 40, CV_8UC1);
  for (InstanceMethod m : {InstanceMethod::components, InstanceMethod::watershed}) {
    const cv::Mat labels = label_instances(mask, m);
    CHECK(labels.type() == CV_32SC1);
    CHECK(cv::countNonZero(labels) == 0);
  }
}

TEST_CASE("masks and outputs of the wrong kind are refused by name") {
  using cgpip::test::error_message;
  const cv::Mat mask = two_overlapping_disks();
  CHECK_THAT(error_message<std::invalid_argument>([] { label_instances(cv::Mat(), InstanceMethod::components); }),
             Catch::Contains("empty"));
  CHECK_THAT(error_message<std::invalid_argument>(
                 [] { label_instances(cv::Mat::zeros(10, 10, CV_8UC3), InstanceMethod::components); }),
             Catch::Contains("CV_8UC1") && Catch::Contains("CV_8UC3"));
  CHECK_THAT(error_message<std::invalid_argument>(
                 [] { label_instances(cv::Mat::zeros(10, 10, CV_32FC1), InstanceMethod::watershed); }),
             Catch::Contains("CV_32FC1"));
  CHECK_THAT(error_message<std::invalid_argument>(
                 [&] { label_instances(mask, InstanceMethod::watershed, cv::Mat::zeros(10, 10, CV_32FC1)); }),
             Catch::Contains("10x10"));
  CHECK_THAT(error_message<std::invalid_argument>(
                 [&] { label_instances(mask, InstanceMethod::watershed, cv::Mat::zeros(mask.size(), CV_16UC1)); }),
             Catch::Contains("CV_16UC1"));
  const cv::Mat huge(1, int(cgpip::instances::kMaxInstancePixels + 1), CV_8UC1, cv::Scalar(0));
  CHECK_THAT(error_message<std::invalid_argument>([&] { label_instances(huge, InstanceMethod::components); }),
             Catch::Contains("more than"));
}

TEST_CASE("a mask of noise with 250 000 components labels and matches in linear time") {
  // Every other pixel of every other row: isolated under 8-connectivity, the most components a mask can have.
  cv::Mat mask = cv::Mat::zeros(1000, 1000, CV_8UC1);
  for (int y = 0; y < mask.rows; y += 2) {
    for (int x = 0; x < mask.cols; x += 2) mask.at<uchar>(y, x) = 255;
  }
  const auto start = std::chrono::steady_clock::now();
  const cv::Mat components = label_instances(mask, InstanceMethod::components);
  const cv::Mat watershed = label_instances(mask, InstanceMethod::watershed);
  CHECK(instance_count(components) == 250000);
  CHECK(instance_count(watershed) == 250000);
  cv::Mat truth = cv::Mat::zeros(mask.size(), CV_32SC1);
  cv::rectangle(truth, cv::Rect(100, 100, 300, 300), 1, cv::FILLED);
  const auto noise = cgpip::instances::match_instances(components, truth);
  CHECK(noise.true_positives == 0);
  CHECK(noise.false_positives == 250000);
  CHECK(noise.false_negatives == 1);
  CHECK(cgpip::instances::match_instances(components, watershed).ap() == 1.0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WARN("labelled twice and matched twice 250 000 components in " << seconds << " s");
  CHECK(seconds < 30);  // a dense 250 000 x 250 000 IoU matrix would not fit in memory, let alone this time
}
