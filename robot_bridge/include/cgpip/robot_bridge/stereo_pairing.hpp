#pragma once
// Pairs left and right camera frames by their envelope stamps. The iCub's two grabbers (and `cgpip sim`) stamp
// the frames of one instant alike, so an equal sequence number pairs them; grabbers with their own counters pair
// by the nearest time within a tolerance instead. Two free-running grabbers drift against each other by up to half
// a frame period, so by default the tolerance is half the frame period measured on the stream (the median of the
// last 32 stamp intervals of each eye); a fixed 10 ms left 17% of frames unpaired. Frames older than a paired one, or older than max_age behind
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
  // s: frames within this of each other are of one instant; 0: half the measured frame period (10 ms until there
  // are intervals to measure).
  double time_tolerance = 0;
  double max_age = 0.5;        // s behind the newest frame of either eye
  std::size_t max_queue = 16;  // per eye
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
  // The tolerance pop() uses now, and the frame period it is measured from (0 while unknown).
  double tolerance() const;
  double frame_period() const;
  // Frames that arrived, and pairs made of them: the pairing rate is 2 * pairs / frames.
  std::size_t frames() const { return frames_; }
  std::size_t pairs() const { return pairs_; }
  std::size_t queued_left() const { return left_.size(); }
  std::size_t queued_right() const { return right_.size(); }

 private:
  void push(std::deque<StampedFrame>& q, StampedFrame f);
  void drop_stale();
  PairingOptions options_;
  std::deque<StampedFrame> left_, right_;  // arrival order
  std::deque<double> intervals_[2];        // the last stamp intervals of each eye, s
  double last_time_[2] = {-1, -1};
  std::size_t dropped_ = 0, frames_ = 0, pairs_ = 0;
  double newest_ = -1e300;
};

}  // namespace cgpip::robot_bridge
