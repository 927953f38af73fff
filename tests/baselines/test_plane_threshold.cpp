#include <catch2/catch.hpp>

#include "cgpip/baselines/plane_threshold.hpp"
#include "island/synthetic.hpp"

using namespace cgpip;
using namespace cgpip::test;

TEST_CASE("the plane-threshold baseline finds the best plane and threshold by exhaustive search") {
  const auto samples = synthetic_samples(3, {30, 20}, 2);  // real-valued planes
  const PlaneThreshold d = fit_plane_threshold(samples);
  // Brute force over every plane, threshold and polarity with the engine's own confusion counting.
  double best = -1;
  for (int k = 0; k < 7; ++k)
    for (int t = -1; t < 256; ++t) {
      Confusion c;
      for (const Sample& s : samples) c += confusion(s.planes[static_cast<std::size_t>(k)], s.target, t);
      best = std::max(best, std::abs(c.mcc()));
    }
  CHECK(d.training.mcc() == Approx(best));
  CHECK(score_plane_threshold(d, samples).mcc() == Approx(best));
  // The mask was made from plane 2 above 150, so that plane separates it perfectly.
  CHECK(d.plane == 2);
  CHECK(best == Approx(1.0));
}

TEST_CASE("an inverted baseline marks the object as foreground") {
  auto samples = synthetic_samples(2, {20, 20}, 3);
  for (Sample& s : samples) s.target = s.planes[2] <= 150;  // the object is now the dark part
  const PlaneThreshold d = fit_plane_threshold(samples);
  CHECK(d.inverted);
  CHECK(score_plane_threshold(d, samples).mcc() > 0.99);
}
