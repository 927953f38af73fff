#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "baselines/same_confusion.hpp"
#include "cgpip/baselines/pixel_forest.hpp"
#include "cgpip/baselines/plane_threshold.hpp"
#include "island/synthetic.hpp"

using namespace cgpip;
using test::check_same;

namespace {

const cv::Size kSize(64, 64);

Sample uniform_sample(cv::RNG& rng, int index) {
  Sample s;
  s.name = std::to_string(index);
  for (int k = 0; k < 7; ++k) {
    cv::Mat p(kSize, CV_32FC1);
    rng.fill(p, cv::RNG::UNIFORM, 0.0, 256.0);
    s.planes.push_back(p);
  }
  return s;
}

// Foreground where exactly one of planes 1 and 4 is bright: every plane alone is independent of the mask.
std::vector<Sample> xor_samples(int count, std::uint64_t seed) {
  cv::RNG rng(seed);
  std::vector<Sample> out;
  for (int i = 0; i < count; ++i) {
    Sample s = uniform_sample(rng, i);
    s.target = (s.planes[1] > 128) ^ (s.planes[4] > 128);
    out.push_back(std::move(s));
  }
  return out;
}

// A disc of radius 3 (29 pixels, 0.7% of the image) whose pixels have a rare colour: bright in planes 2 and 6,
// dark in plane 5. About 0.1% of the background has that colour too.
std::vector<Sample> tiny_object_samples(int count, std::uint64_t seed) {
  cv::RNG rng(seed);
  std::vector<Sample> out;
  for (int i = 0; i < count; ++i) {
    Sample s = uniform_sample(rng, i);
    s.target = cv::Mat::zeros(kSize, CV_8UC1);
    cv::circle(s.target, {rng.uniform(8, 56), rng.uniform(8, 56)}, 3, cv::Scalar(255), cv::FILLED);
    for (const int k : {2, 5, 6}) {
      cv::Mat colour(kSize, CV_32FC1);
      rng.fill(colour, cv::RNG::UNIFORM, k == 5 ? 0.0 : 230.0, k == 5 ? 26.0 : 256.0);
      colour.copyTo(s.planes[static_cast<std::size_t>(k)], s.target);
    }
    out.push_back(std::move(s));
  }
  return out;
}

// Pixels with probability > t against the mask, counted one by one.
Confusion count_above(const cv::Mat& probability, const cv::Mat& target, double t) {
  Confusion c;
  for (int r = 0; r < target.rows; ++r)
    for (int x = 0; x < target.cols; ++x) {
      const bool p = probability.at<float>(r, x) > t, f = target.at<unsigned char>(r, x) != 0;
      (p ? (f ? c.tp : c.fp) : (f ? c.fn : c.tn))++;
    }
  return c;
}

Confusion count_above(const PixelForest& forest, std::span<const Sample> samples, double t) {
  Confusion total;
  for (const Sample& s : samples) total += count_above(forest.probability(s), s.target, t);
  return total;
}

PixelForestOptions small_forest() {
  PixelForestOptions o;
  o.trees = 20;
  o.samples_per_class = 4000;
  return o;
}

}  // namespace

TEST_CASE("pixel forest: solves a two-plane XOR that no single plane threshold can") {
  const auto training = xor_samples(4, 1), validation = xor_samples(3, 2);
  const PixelForest forest = PixelForest::fit(training, small_forest());
  const Confusion v = count_above(forest, validation, forest.threshold());
  check_same(forest.score(validation), v);
  CHECK(v.mcc() > 0.9);
  const PlaneThreshold baseline = fit_plane_threshold(training);
  CHECK(score_plane_threshold(baseline, validation).mcc() < 0.3);

  const cv::Mat p = forest.probability(validation.front()), m = forest.mask(validation.front());
  REQUIRE(p.type() == CV_32FC1);
  REQUIRE(m.type() == CV_8UC1);
  REQUIRE(p.size() == kSize);
  REQUIRE(m.size() == kSize);
  double lo = 0, hi = 0;
  cv::minMaxLoc(p, &lo, &hi);
  CHECK(lo >= 0.0);
  CHECK(hi <= 1.0);
  CHECK(cv::countNonZero(m != ((p > forest.threshold()) & 255)) == 0);
}

TEST_CASE("pixel forest: the threshold is the grid point with the best MCC over all training pixels") {
  const auto training = tiny_object_samples(4, 3);
  const PixelForest forest = PixelForest::fit(training, small_forest());
  int best_k = 0;
  double best = -2;
  for (int k = 1; k <= 99; ++k) {
    const double m = count_above(forest, training, k / 100.0).mcc();
    if (m > best) best = m, best_k = k;
  }
  CHECK(forest.threshold() == Approx(best_k / 100.0));
  check_same(forest.training(), count_above(forest, training, best_k / 100.0));
  check_same(forest.score(training), forest.training());
}

TEST_CASE("pixel forest: a tiny object is still found thanks to class-balanced sampling") {
  const auto training = tiny_object_samples(4, 4), validation = tiny_object_samples(4, 5);
  // 200 background pixels of 16000: a uniform sample of 400 training pixels would hold about 3 of the object's
  // ~116, too few for a leaf (min_sample_count 10). The balanced sample holds all of them.
  PixelForestOptions o = small_forest();
  o.samples_per_class = 200;
  const PixelForest forest = PixelForest::fit(training, o);
  INFO("threshold " << forest.threshold());
  CHECK(forest.training().mcc() > 0.8);
  CHECK(forest.score(validation).mcc() > 0.8);
}

TEST_CASE("pixel forest: the same seed gives the same forest, another seed another one") {
  const auto training = xor_samples(2, 6);
  const Sample probe = xor_samples(1, 7).front();
  PixelForestOptions o = small_forest();
  o.trees = 10;
  o.samples_per_class = 1000;
  cv::theRNG().state = 12345;
  const cv::Mat a = PixelForest::fit(training, o).probability(probe);
  CHECK(cv::theRNG().state == 12345u);  // the caller's random stream is left alone
  cv::theRNG().state = 999;             // and the forest does not depend on it
  const cv::Mat b = PixelForest::fit(training, o).probability(probe);
  CHECK(cv::countNonZero(a != b) == 0);
  o.seed = 2;
  const cv::Mat c = PixelForest::fit(training, o).probability(probe);
  CHECK(cv::countNonZero(a != c) > 0);
}

TEST_CASE("pixel forest: training without foreground, without background or with mixed plane counts is refused") {
  auto samples = test::synthetic_samples(2, {16, 16}, 1);
  SECTION("no foreground") {
    for (Sample& s : samples) s.target.setTo(0);
    CHECK_THROWS_AS(PixelForest::fit(samples), std::invalid_argument);
    CHECK_THROWS_WITH(PixelForest::fit(samples), Catch::Contains("no foreground"));
  }
  SECTION("no background") {
    for (Sample& s : samples) s.target.setTo(255);
    CHECK_THROWS_WITH(PixelForest::fit(samples), Catch::Contains("no background"));
  }
  SECTION("plane counts differ") {
    samples.back().planes.pop_back();
    CHECK_THROWS_AS(PixelForest::fit(samples), std::invalid_argument);
  }
  SECTION("no images") { CHECK_THROWS_AS(PixelForest::fit({}), std::invalid_argument); }
}
