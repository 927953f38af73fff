#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <opencv2/core.hpp>

#include "cgpip/functions/ops.hpp"
#include "cgpip/island/fitness.hpp"

using namespace cgpip;

TEST_CASE("MCC follows the formula and is 0 where the denominator vanishes") {
  Confusion c{40, 10, 45, 5};
  const double expected = (40.0 * 45 - 10.0 * 5) / std::sqrt(50.0 * 45 * 55 * 50);
  CHECK(c.mcc() == Approx(expected));
  CHECK(c.accuracy() == Approx(85.0 / 100));
  CHECK(c.precision() == Approx(40.0 / 50));
  CHECK(c.recall() == Approx(40.0 / 45));
  CHECK(Confusion{0, 0, 10, 5}.mcc() == 0.0);  // nothing predicted
  CHECK(Confusion{10, 5, 0, 0}.mcc() == 0.0);  // everything predicted
  CHECK(Confusion{7, 0, 9, 0}.mcc() == Approx(1.0));
  CHECK(Confusion{0, 9, 0, 7}.mcc() == Approx(-1.0));
  CHECK(mcc_fitness(Confusion{0, 9, 0, 7}) == Approx(0.0).margin(1e-12));
  CHECK(c.inverted().mcc() == Approx(-c.mcc()));
}

TEST_CASE("the confusion counts match a per-pixel count, pixel > threshold being foreground") {
  cv::RNG rng(12);
  for (int t = 0; t < 20; ++t) {
    const int w = rng.uniform(1, 70), h = rng.uniform(1, 50);
    cv::Mat out(h, w, CV_32FC1), mask(h, w, CV_8UC1);
    rng.fill(out, cv::RNG::UNIFORM, -50, 300);
    rng.fill(mask, cv::RNG::UNIFORM, 0, 3);  // values 0, 1, 2: non-zero is foreground
    // Some pixels exactly at the threshold, which are background.
    out.at<float>(0, 0) = 100.0f;
    const Confusion c = confusion(out, mask, 100.0);
    Confusion ref;
    for (int r = 0; r < h; ++r)
      for (int col = 0; col < w; ++col) {
        const bool p = out.at<float>(r, col) > 100.0f, m = mask.at<unsigned char>(r, col) != 0;
        (p && m ? ref.tp : p ? ref.fp : m ? ref.fn : ref.tn)++;
      }
    REQUIRE(c.tp == ref.tp);
    REQUIRE(c.fp == ref.fp);
    REQUIRE(c.tn == ref.tn);
    REQUIRE(c.fn == ref.fn);
    const Confusion cm = confusion_of_masks(out > 100.0f, mask);
    REQUIRE(cm.tp == ref.tp);
    REQUIRE(cm.tn == ref.tn);
  }
}

TEST_CASE("Type A error saturates the output to 8 bit before comparing") {
  cv::Mat out = (cv::Mat_<float>(1, 4) << -20.0f, 10.4f, 10.6f, 400.0f);
  cv::Mat target = (cv::Mat_<unsigned char>(1, 4) << 0, 10, 10, 250);
  // |0-0| + |10-10| + |11-10| + |255-250|
  CHECK(absolute_error_sum(out, target) == Approx(6.0));
}

TEST_CASE("fitness names parse") {
  CHECK(parse_fitness_type("mcc") == FitnessType::mcc);
  CHECK(parse_fitness_type("mae") == FitnessType::mae);
  CHECK_FALSE(parse_fitness_type("f1"));
}

TEST_CASE("the engine's foreground is exactly ops::binarize's, for thresholds between floats too") {
  cv::RNG rng(5);
  cv::Mat out(30, 30, CV_32FC1), mask(30, 30, CV_8UC1, cv::Scalar(255));
  rng.fill(out, cv::RNG::UNIFORM, 99.0, 101.0);
  out.at<float>(0, 0) = 100.0f;
  out.at<float>(0, 1) = std::nextafter(100.0f, 200.0f);
  for (const double t : {100.0, 100.0 + 1e-9, 100.0 - 1e-9, 99.99999999, 100.5}) {
    const cv::Mat predicted = ops::binarize(out, t, false);
    const Confusion c = confusion(out, mask, t);
    REQUIRE(c.tp == static_cast<std::uint64_t>(cv::countNonZero(predicted)));
  }
}

TEST_CASE("the counting mask counts as the plain confusion does") {
  cv::RNG rng(21);
  for (int t = 0; t < 50; ++t) {
    cv::Mat out(13 + t, 17, CV_32FC1), mask(13 + t, 17, CV_8UC1);
    rng.fill(out, cv::RNG::UNIFORM, -5, 260);
    rng.fill(mask, cv::RNG::UNIFORM, 0, 3);
    mask = mask * 100;  // 0, 100 and 200: any non-zero is foreground
    const double threshold = rng.uniform(-10.0, 270.0);
    const Confusion a = confusion(out, mask, threshold), b = confusion(out, counting_mask(mask), threshold);
    REQUIRE(a.tp == b.tp);
    REQUIRE(a.fp == b.fp);
    REQUIRE(a.tn == b.tn);
    REQUIRE(a.fn == b.fn);
  }
}

TEST_CASE("lowest_mcc_fitness never exceeds the fitness of any completion of the counts") {
  std::mt19937_64 rng(22);
  const auto draw = [&](std::uint64_t n) { return std::uniform_int_distribution<std::uint64_t>(0, n)(rng); };
  for (int t = 0; t < 20000; ++t) {
    const std::uint64_t scale = t % 2 ? 12 : 5000;
    const Confusion seen{draw(scale), draw(scale), draw(scale), draw(scale)};
    const std::uint64_t fg = draw(scale), bg = draw(scale);
    const double bound = lowest_mcc_fitness(seen, fg, bg);
    // A random completion: some of the remaining foreground found, some background taken for foreground.
    const std::uint64_t found = draw(fg), false_alarms = draw(bg);
    Confusion all = seen;
    all += Confusion{found, false_alarms, bg - false_alarms, fg - found};
    REQUIRE(bound <= mcc_fitness(all) + 1e-12);
    // The extremes are completions too: the bound is reached.
    if (t % 7 == 0) {
      Confusion right = seen, wrong = seen;
      right += Confusion{fg, 0, bg, 0};
      wrong += Confusion{0, bg, 0, fg};
      REQUIRE(bound == std::min(mcc_fitness(right), mcc_fitness(wrong)));
    }
  }
}
