#include <catch2/catch.hpp>

#include "cgpip/robot_bridge/stereo_pairing.hpp"

using namespace cgpip::robot_bridge;
using cgpip::yarp::Stamp;

namespace {
StampedFrame frame(int seq, double t, int tag) { return {Stamp{seq, t}, cv::Mat(1, 1, CV_8UC1, cv::Scalar(tag))}; }
int tag(const StampedFrame& f) { return f.image.at<uchar>(0, 0); }
}  // namespace

TEST_CASE("bridge pairing: equal seq pairs, the newest pair wins, older frames are dropped", "[bridge][pairing]") {
  StereoPairer p;
  CHECK_FALSE(p.pop());
  p.push_left(frame(1, 100.0, 1));
  CHECK_FALSE(p.pop());  // no right frame yet
  p.push_left(frame(2, 100.1, 2));
  p.push_right(frame(1, 100.0, 11));
  p.push_right(frame(2, 100.1, 12));
  auto pair = p.pop();
  REQUIRE(pair);
  CHECK(tag(pair->left) == 2);
  CHECK(tag(pair->right) == 12);
  CHECK(p.dropped() == 2);  // seq 1 of both eyes: stale once seq 2 paired
  CHECK(p.queued_left() == 0);
  CHECK(p.queued_right() == 0);
  CHECK_FALSE(p.pop());
}

TEST_CASE("bridge pairing: different counters pair by the nearest time within the tolerance", "[bridge][pairing]") {
  PairingOptions o;
  o.time_tolerance = 0.01;
  StereoPairer p(o);
  p.push_left(frame(500, 10.000, 1));
  p.push_right(frame(7, 9.970, 11));  // 30 ms apart: not the same instant
  CHECK_FALSE(p.pop());
  p.push_right(frame(8, 10.004, 12));  // 4 ms: the same instant
  auto pair = p.pop();
  REQUIRE(pair);
  CHECK(tag(pair->left) == 1);
  CHECK(tag(pair->right) == 12);
  CHECK(p.queued_right() == 0);  // 9.970 is older than a paired frame: it will never pair
  CHECK(p.dropped() == 1);
  p.push_right(frame(9, 10.030, 13));
  p.push_left(frame(501, 10.028, 2));
  pair = p.pop();
  REQUIRE(pair);
  CHECK(tag(pair->right) == 13);
}

TEST_CASE("bridge pairing: stale frames leave the queue", "[bridge][pairing]") {
  PairingOptions o;
  o.max_age = 0.5;
  o.max_queue = 4;
  StereoPairer p(o);
  p.push_left(frame(1, 1.0, 1));
  p.push_left(frame(2, 1.2, 2));
  p.push_right(frame(50, 2.0, 11));  // a second later: the left frames are too old to ever pair
  CHECK(p.queued_left() == 0);
  CHECK(p.dropped() == 2);
  for (int i = 0; i < 10; ++i) p.push_right(frame(60 + i, 2.0 + i * 0.01, 20 + i));
  CHECK(p.queued_right() == 4);  // bounded
  p.push_left(frame(69, 2.09, 3));
  auto pair = p.pop();
  REQUIRE(pair);
  CHECK(tag(pair->right) == 29);
}

TEST_CASE("bridge pairing: two free-running grabbers pair within half the measured frame period", "[bridge][pairing]") {
  // 30 fps each, own counters, the right one drifting from 0 to 16 ms behind the left over 300 frames: what two
  // independent fakeFrameGrabbers do. A fixed 10 ms tolerance leaves the frames beyond 10 ms of drift unpaired.
  auto run = [](PairingOptions o) {
    StereoPairer p(o);
    std::size_t paired = 0;
    const double period = 1.0 / 30;
    for (int i = 0; i < 300; ++i) {
      const double t = 100.0 + i * period;
      p.push_left(frame(i, t, i));
      p.push_right(frame(5000 + i, t + 0.016 * i / 300.0, 1000 + i));
      if (p.pop()) ++paired;
    }
    return std::make_pair(paired, p);
  };
  PairingOptions fixed;
  fixed.time_tolerance = 0.010;
  const auto [fixed_pairs, fixed_pairer] = run(fixed);
  const auto [measured_pairs, measured] = run(PairingOptions{});
  CHECK(fixed_pairs < 200);      // about 10/16 of them
  CHECK(measured_pairs >= 295);  // all but the first few, while the period is being measured
  CHECK(measured.frame_period() == Approx(1.0 / 30).epsilon(0.01));
  CHECK(measured.tolerance() == Approx(1.0 / 60).epsilon(0.01));
  CHECK(measured.frames() == 600);
  CHECK(measured.pairs() == measured_pairs);
  CHECK(fixed_pairer.tolerance() == 0.010);
}

#include <algorithm>
#include <thread>

#include "cgpip/fake_robot/simulator.hpp"
#include "cgpip/yarp/port.hpp"
#include "support/sanitizer_slowdown.hpp"

TEST_CASE("bridge pairing: the simulator's free-running cameras (cgpip sim --camera-skew) pair by their stamps",
          "[bridge][pairing][sim]") {
  // The right camera of `cgpip sim --camera-skew 16 --fps 30` counts its own frames and lags the left by 0 to 16 ms
  // and back over 10 s. Its real stamps, as they come over loopback for 6 s, go through the pairer in the order
  // of their instants: the measured tolerance pairs nearly all, a fixed 10 ms one misses those beyond 10 ms.
  cgpip::fake_robot::SimOptions o;
  o.yarp_port = 0;
  o.fps = 30;
  o.camera_skew = 0.016;
  cgpip::fake_robot::Simulator sim(o);
  sim.start();
  cgpip::yarp::NameClient names(sim.name_server());
  struct Arrival {
    bool left;
    Stamp stamp;
  };
  std::vector<Arrival> left, right;
  auto read = [&](const char* port, std::vector<Arrival>& out, bool is_left) {
    auto reader = cgpip::yarp::StreamReader::open(
        names, port, is_left ? "pair_left" : "pair_right",
        {cgpip::yarp::Carrier::fast_tcp, cgpip::yarp::YarpVersion::v3, cgpip::test::slow(cgpip::yarp::Millis(3000))});
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(6);
    while (std::chrono::steady_clock::now() < until) {
      auto m = reader.read(cgpip::test::slow(cgpip::yarp::Millis(3000)));
      if (!m || !m->envelope()) break;
      out.push_back({is_left, *Stamp::parse(*m->envelope())});
    }
  };
  std::thread l([&] { read("/icub/cam/left", left, true); });
  read("/icub/cam/right", right, false);
  l.join();
  sim.stop();
  REQUIRE(left.size() > 60);
  REQUIRE(right.size() > 60);
  // Two counters: no right frame has a left frame's number.
  CHECK(std::none_of(right.begin(), right.end(), [&](const Arrival& r) {
    return std::any_of(left.begin(), left.end(), [&](const Arrival& a) { return a.stamp.seq == r.stamp.seq; });
  }));
  std::vector<Arrival> all = left;
  all.insert(all.end(), right.begin(), right.end());
  std::stable_sort(all.begin(), all.end(),
                   [](const Arrival& a, const Arrival& b) { return a.stamp.time < b.stamp.time; });
  auto pairs = [&](PairingOptions po) {
    StereoPairer p(po);
    std::size_t n = 0;
    for (const Arrival& a : all) {
      if (a.left)
        p.push_left(frame(a.stamp.seq, a.stamp.time, 0));
      else
        p.push_right(frame(a.stamp.seq, a.stamp.time, 1));
      if (p.pop()) ++n;
    }
    return n;
  };
  PairingOptions fixed;
  fixed.time_tolerance = 0.010;
  const std::size_t measured = pairs(PairingOptions{}), fixed_pairs = pairs(fixed);
  const std::size_t frames = std::min(left.size(), right.size());
  WARN("pairing with the simulator's drifting cameras: measured tolerance " << measured << " of " << frames
                                                                            << " frames, fixed 10 ms " << fixed_pairs);
  CHECK(measured >= frames * 9 / 10);
  CHECK(fixed_pairs < measured);
}
