#pragma once
// Pairs left and right camera frames by their envelope stamps. The iCub's two grabbers (and `cgpip sim`) stamp
// the frames of one instant alike, so an equal sequence number pairs them; grabbers with their own counters pair
// by the nearest time within a tolerance instead. Frames older than a paired one, or older than max_age behind
// the newest frame seen, are stale and dropped: the bridge always works on the newest pair, as a YARP reader that
// falls behind does.

#include <cstddef>
#include <deque>
#include <optional>
#include <utility>

#include <opencv2/core.hpp>

#include "cgpip/yarp/wire.hpp"

namespace cgpip::robot_bridge {

struct StampedFrame {
  cgpip::yarp::Stamp stamp;  // from the envelope; a frame without one gets the arrival time and seq -1
  cv::Mat image;
};

struct StereoPair {
  StampedFrame left, right;
};

struct PairingOptions {
  double time_tolerance = 0.010;  // s: the grabbers of one instant stamp within this of each other
  double max_age = 0.5;           // s behind the newest frame of either eye
  std::size_t max_queue = 16;     // per eye
};

class StereoPairer {
 public:
  explicit StereoPairer(PairingOptions options = {}) : options_(options) {}
  void push_left(StampedFrame f) { push(left_, std::move(f)); }
  void push_right(StampedFrame f) { push(right_, std::move(f)); }
  // The newest pair (equal seq first, else nearest time within the tolerance); it and everything older leave
  // the queues. nullopt when no frames pair yet.
  std::optional<StereoPair> pop();
  std::size_t dropped() const { return dropped_; }
  std::size_t queued_left() const { return left_.size(); }
  std::size_t queued_right() const { return right_.size(); }

 private:
  void push(std::deque<StampedFrame>& q, StampedFrame f);
  void drop_stale();
  PairingOptions options_;
  std::deque<StampedFrame> left_, right_;  // arrival order
  std::size_t dropped_ = 0;
  double newest_ = -1e300;
};

}  // namespace cgpip::robot_bridge
