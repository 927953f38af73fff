// The bootstrap intervals behind "validation MCC 0.80 (0.76..0.83 over the images redrawn)" and the
// segmentation table's "above / below / not told apart": checked on cases whose answer is known without them.

#include <catch2/catch.hpp>

#include <vector>

#include "cgpip/island/score_interval.hpp"

using namespace cgpip;

namespace {

// A confusion of 100 pixels with the given counts of foreground found and missed, and false alarms.
Confusion image(std::uint64_t tp, std::uint64_t fn, std::uint64_t fp) { return {tp, fp, 100 - tp - fn - fp, fn}; }

double pooled(const std::vector<Confusion>& v) {
  Confusion s;
  for (const Confusion& c : v) s += c;
  return s.mcc();
}

}  // namespace

TEST_CASE("mcc interval: the pooled MCC, an interval about it, and none where every image is the same") {
  const std::vector<Confusion> varied = {image(19, 1, 1), image(10, 10, 8), image(9, 1, 1), image(20, 20, 12)};
  const ScoreInterval v = mcc_interval(varied, 4000, 5);
  CHECK(v.value == Approx(pooled(varied)));
  CHECK(v.low < v.value);
  CHECK(v.value < v.high);
  CHECK(v.images == 4);
  CHECK(v.resamples == 4000);
  // A redrawn set of identical images pools to the same MCC.
  const std::vector<Confusion> same(6, image(15, 3, 4));
  const ScoreInterval s = mcc_interval(same, 500, 5);
  CHECK(s.low == Approx(s.value));
  CHECK(s.high == Approx(s.value));
}

TEST_CASE("mcc interval: the more the images disagree, the wider the interval; one seed, one interval") {
  const std::vector<Confusion> close = {image(18, 2, 2), image(17, 3, 2), image(18, 2, 3), image(17, 3, 3)};
  const std::vector<Confusion> apart = {image(20, 0, 0), image(4, 16, 14), image(20, 0, 0), image(4, 16, 14)};
  const ScoreInterval c = mcc_interval(close, 2000, 9), a = mcc_interval(apart, 2000, 9);
  CHECK(a.high - a.low > 4 * (c.high - c.low));
  const ScoreInterval again = mcc_interval(apart, 2000, 9);
  CHECK(again.low == a.low);
  CHECK(again.high == a.high);
}

TEST_CASE("paired interval: a method against itself differs by nothing on every draw") {
  const std::vector<Confusion> a = {image(10, 2, 3), image(30, 0, 9), image(5, 5, 1), image(20, 4, 0)};
  const ScoreInterval p = paired_mcc_interval({a, a}, a, 500, 7);
  CHECK(p.value == 0);
  CHECK(p.low == 0);
  CHECK(p.high == 0);
  CHECK(std::string(reading(p)) == "not told apart");
}

TEST_CASE("paired interval: better on every image is above on every draw, worse is below") {
  const std::vector<Confusion> good = {image(19, 1, 1), image(28, 2, 0), image(9, 1, 1), image(38, 2, 2)};
  const std::vector<Confusion> poor = {image(12, 8, 6), image(20, 10, 7), image(6, 4, 5), image(25, 15, 9)};
  const ScoreInterval above = paired_mcc_interval({good}, poor, 2000, 3);
  CHECK(above.low > 0);
  CHECK(std::string(reading(above)) == "above");
  const ScoreInterval below = paired_mcc_interval({poor}, good, 2000, 3);
  CHECK(below.high < 0);
  CHECK(std::string(reading(below)) == "below");
}

TEST_CASE("paired interval: the difference is the runs' mean pooled MCC minus the baseline's") {
  const std::vector<Confusion> r1 = {image(10, 2, 3), image(30, 0, 9)}, r2 = {image(8, 4, 1), image(25, 5, 2)},
                               base = {image(11, 1, 8), image(20, 10, 4)};
  const ScoreInterval p = paired_mcc_interval({r1, r2}, base, 100, 1);
  CHECK(p.value == Approx((pooled(r1) + pooled(r2)) / 2 - pooled(base)));
}

TEST_CASE("paired interval: images that disagree give an interval across zero") {
  // The run wins clearly on two images and loses as clearly on two: which it is depends on the draw.
  const std::vector<Confusion> run = {image(20, 0, 0), image(20, 0, 0), image(5, 15, 10), image(5, 15, 10)};
  const std::vector<Confusion> base = {image(5, 15, 10), image(5, 15, 10), image(20, 0, 0), image(20, 0, 0)};
  const ScoreInterval p = paired_mcc_interval({run}, base, 4000, 11);
  CHECK(p.low < 0);
  CHECK(p.high > 0);
}

TEST_CASE("score intervals refuse what they cannot resample") {
  const std::vector<Confusion> a = {image(10, 2, 3), image(30, 0, 9)}, b = {image(10, 2, 3)};
  CHECK_THROWS_AS(paired_mcc_interval({a}, b, 10, 1), std::invalid_argument);
  CHECK_THROWS_AS(paired_mcc_interval({}, a, 10, 1), std::invalid_argument);
  CHECK_THROWS_AS(mcc_interval({}, 10, 1), std::invalid_argument);
  CHECK_THROWS_AS(mcc_interval(a, 0, 1), std::invalid_argument);
}
