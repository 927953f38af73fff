#include <catch2/catch.hpp>

#include "baselines/same_confusion.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include <opencv2/imgproc.hpp>

#include "cgpip/baselines/otsu_plane.hpp"

using namespace cgpip;
using test::check_same;

namespace {

constexpr int kObjectPlane = 3;

// Plane 3 carries a disc: brighter (or darker) than the background, both with Gaussian noise so that the
// histogram has no gaps, and every image with its own brightness so that one threshold for all would not do.
std::vector<Sample> bimodal_samples(int count, std::uint64_t seed, bool dark_object) {
  cv::RNG rng(seed);
  const cv::Size size(64, 64);
  std::vector<Sample> out;
  for (int i = 0; i < count; ++i) {
    Sample s;
    s.name = std::to_string(i);
    s.target = cv::Mat::zeros(size, CV_8UC1);
    cv::circle(s.target, {rng.uniform(16, 48), rng.uniform(16, 48)}, rng.uniform(12, 20), cv::Scalar(255), cv::FILLED);
    const double offset = rng.uniform(-40.0, 40.0);
    const double object = dark_object ? 80 : 170, background = dark_object ? 170 : 80;
    for (int k = 0; k < 7; ++k) {
      cv::Mat p(size, CV_32FC1);
      if (k != kObjectPlane) {
        rng.fill(p, cv::RNG::UNIFORM, 0.0, 256.0);
      } else {
        rng.fill(p, cv::RNG::NORMAL, background + offset, 15.0);
        cv::Mat o(size, CV_32FC1);
        rng.fill(o, cv::RNG::NORMAL, object + offset, 15.0);
        o.copyTo(p, s.target);
      }
      s.planes.push_back(p);
    }
    out.push_back(std::move(s));
  }
  return out;
}

// The 8-bit plane, rounded to nearest-even and saturated like OpenCV's conversion.
cv::Mat to_8bit(const cv::Mat& plane) {
  cv::Mat out(plane.size(), CV_8UC1);
  for (int r = 0; r < plane.rows; ++r)
    for (int c = 0; c < plane.cols; ++c)
      out.at<unsigned char>(r, c) =
          static_cast<unsigned char>(std::clamp(std::nearbyint(plane.at<float>(r, c)), 0.0f, 255.0f));
  return out;
}

// Otsu's threshold by brute force: the first t maximising the between-class variance n0 n1 (mu0 - mu1)^2 of
// the classes v <= t and v > t.
int brute_force_otsu(const cv::Mat& plane8) {
  std::array<double, 256> hist{};
  for (int r = 0; r < plane8.rows; ++r)
    for (int c = 0; c < plane8.cols; ++c) hist[plane8.at<unsigned char>(r, c)]++;
  double best = -1;
  int best_t = 0;
  for (int t = 0; t < 256; ++t) {
    double n0 = 0, n1 = 0, sum0 = 0, sum1 = 0;
    for (int v = 0; v <= t; ++v) n0 += hist[v], sum0 += v * hist[v];
    for (int v = t + 1; v < 256; ++v) n1 += hist[v], sum1 += v * hist[v];
    if (n0 == 0 || n1 == 0) continue;
    const double gap = sum0 / n0 - sum1 / n1;
    const double between = n0 * n1 * gap * gap;
    if (between > best) best = between, best_t = t;
  }
  return best_t;
}

cv::Mat reference_mask(const Sample& s, int plane, bool inverted) {
  const cv::Mat p8 = to_8bit(s.planes[static_cast<std::size_t>(plane)]);
  const int t = brute_force_otsu(p8);
  cv::Mat out(p8.size(), CV_8UC1);
  for (int r = 0; r < p8.rows; ++r)
    for (int c = 0; c < p8.cols; ++c)
      out.at<unsigned char>(r, c) = (p8.at<unsigned char>(r, c) > t) != inverted ? 255 : 0;
  return out;
}

Confusion count(const cv::Mat& predicted, const cv::Mat& target) {
  Confusion c;
  for (int r = 0; r < target.rows; ++r)
    for (int x = 0; x < target.cols; ++x) {
      const bool p = predicted.at<unsigned char>(r, x) != 0, t = target.at<unsigned char>(r, x) != 0;
      (p ? (t ? c.tp : c.fp) : (t ? c.fn : c.tn))++;
    }
  return c;
}

Confusion reference_score(std::span<const Sample> samples, int plane, bool inverted) {
  Confusion total;
  for (const Sample& s : samples) total += count(reference_mask(s, plane, inverted), s.target);
  return total;
}

// Plane and polarity of the best summed MCC, by brute force over the reference masks.
std::pair<int, bool> reference_choice(std::span<const Sample> training) {
  std::pair<int, bool> best{0, false};
  double best_mcc = -2;
  for (int k = 0; k < 7; ++k)
    for (const bool inverted : {false, true}) {
      const double m = reference_score(training, k, inverted).mcc();
      if (m > best_mcc) best_mcc = m, best = {k, inverted};
    }
  return best;
}

}  // namespace

TEST_CASE("otsu baseline: per image thresholds, plane and polarity match a brute-force Otsu") {
  const auto training = bimodal_samples(3, 1, false);
  // The images' own thresholds differ, so a single threshold for all of them would give other masks.
  std::set<int> thresholds;
  for (const Sample& s : training) thresholds.insert(brute_force_otsu(to_8bit(s.planes[kObjectPlane])));
  REQUIRE(thresholds.size() > 1);

  const OtsuPlane d = fit_otsu_plane(training);
  const auto [plane, inverted] = reference_choice(training);
  CHECK(plane == kObjectPlane);
  CHECK_FALSE(inverted);
  CHECK(d.plane == plane);
  CHECK(d.inverted == inverted);
  check_same(d.training, reference_score(training, plane, inverted));
  CHECK(d.training.mcc() > 0.8);
  for (const Sample& s : training) {
    const cv::Mat mask = otsu_plane_mask(d, s);
    REQUIRE(mask.type() == CV_8UC1);
    CHECK(cv::countNonZero(mask != reference_mask(s, plane, inverted)) == 0);
    CHECK(cv::countNonZero((mask != 0) & (mask != 255)) == 0);
  }
}

TEST_CASE("otsu baseline: a dark object takes the inverted polarity, and scores count every pixel") {
  const auto training = bimodal_samples(3, 2, true);
  const auto validation = bimodal_samples(4, 3, true);
  const OtsuPlane d = fit_otsu_plane(training);
  CHECK(d.plane == kObjectPlane);
  CHECK(d.inverted);
  check_same(d.training, reference_score(training, kObjectPlane, true));
  const Confusion v = score_otsu_plane(d, validation);
  check_same(v, reference_score(validation, kObjectPlane, true));
  CHECK(v.total() == 4u * 64 * 64);
  CHECK(v.mcc() > 0.8);
}

TEST_CASE("otsu baseline: no training images is an error") {
  CHECK_THROWS_AS(fit_otsu_plane({}), std::invalid_argument);
}
