// The paired bootstrap behind the segmentation table's "above / below / not told apart": checked against
// cases whose answer is known without it.

#include <catch2/catch.hpp>

#include <vector>

#include "bench/paired_bootstrap.hpp"

using namespace cgpip;
using bench::paired_bootstrap;

namespace {

// A confusion of 100 pixels with the given counts of foreground found and missed, and false alarms.
Confusion image(std::uint64_t tp, std::uint64_t fn, std::uint64_t fp) { return {tp, fp, 100 - tp - fn - fp, fn}; }

}  // namespace

TEST_CASE("paired bootstrap: a method against itself differs by nothing on every draw") {
  const std::vector<Confusion> a = {image(10, 2, 3), image(30, 0, 9), image(5, 5, 1), image(20, 4, 0)};
  const auto p = paired_bootstrap({a, a}, a, 500, 7);
  CHECK(p.difference == 0);
  CHECK(p.low == 0);
  CHECK(p.high == 0);
  CHECK(p.images == 4);
}

TEST_CASE("paired bootstrap: better on every image is above on every draw, worse is below") {
  const std::vector<Confusion> good = {image(19, 1, 1), image(28, 2, 0), image(9, 1, 1), image(38, 2, 2)};
  const std::vector<Confusion> poor = {image(12, 8, 6), image(20, 10, 7), image(6, 4, 5), image(25, 15, 9)};
  const auto above = paired_bootstrap({good}, poor, 2000, 3);
  CHECK(above.low > 0);
  CHECK(above.low <= above.difference);
  CHECK(above.difference <= above.high);
  const auto below = paired_bootstrap({poor}, good, 2000, 3);
  CHECK(below.high < 0);
}

TEST_CASE("paired bootstrap: the difference is the runs' mean pooled MCC minus the baseline's") {
  const std::vector<Confusion> r1 = {image(10, 2, 3), image(30, 0, 9)}, r2 = {image(8, 4, 1), image(25, 5, 2)},
                               base = {image(11, 1, 8), image(20, 10, 4)};
  const auto pooled = [](const std::vector<Confusion>& v) {
    Confusion s;
    for (const Confusion& c : v) s += c;
    return s.mcc();
  };
  const auto p = paired_bootstrap({r1, r2}, base, 100, 1);
  CHECK(p.difference == Approx((pooled(r1) + pooled(r2)) / 2 - pooled(base)));
}

TEST_CASE("paired bootstrap: images that disagree give an interval across zero, and one seed one interval") {
  // The run wins clearly on two images and loses as clearly on two: which it is depends on the draw.
  const std::vector<Confusion> run = {image(20, 0, 0), image(20, 0, 0), image(5, 15, 10), image(5, 15, 10)};
  const std::vector<Confusion> base = {image(5, 15, 10), image(5, 15, 10), image(20, 0, 0), image(20, 0, 0)};
  const auto p = paired_bootstrap({run}, base, 4000, 11);
  CHECK(p.low < 0);
  CHECK(p.high > 0);
  const auto again = paired_bootstrap({run}, base, 4000, 11);
  CHECK(again.low == p.low);
  CHECK(again.high == p.high);
}

TEST_CASE("paired bootstrap: runs of other images than the baseline's are refused") {
  const std::vector<Confusion> a = {image(10, 2, 3), image(30, 0, 9)}, b = {image(10, 2, 3)};
  CHECK_THROWS_AS(paired_bootstrap({a}, b, 10, 1), std::invalid_argument);
  CHECK_THROWS_AS(paired_bootstrap({}, a, 10, 1), std::invalid_argument);
  CHECK_THROWS_AS(paired_bootstrap({a}, a, 0, 1), std::invalid_argument);
}
