#include "cgpip/robot_bridge/stereo_pairing.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace cgpip::robot_bridge {

namespace {
constexpr std::size_t kIntervals = 32;
constexpr double kFallbackTolerance = 0.010;
}  // namespace

double StereoPairer::frame_period() const {
  std::vector<double> all;
  for (const auto& eye : intervals_) all.insert(all.end(), eye.begin(), eye.end());
  if (all.size() < 4) return 0;
  std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(all.size() / 2), all.end());
  return all[all.size() / 2];
}

double StereoPairer::tolerance() const {
  if (options_.time_tolerance > 0) return options_.time_tolerance;
  const double period = frame_period();
  return period > 0 ? period / 2 : kFallbackTolerance;
}

void StereoPairer::push(std::deque<StampedFrame>& q, StampedFrame f) {
  ++frames_;
  const int eye = &q == &left_ ? 0 : 1;
  // Intervals of a plausible camera (up to 10 s a frame); a stamp that goes back starts the measure again.
  const double dt = f.stamp.time - last_time_[eye];
  if (last_time_[eye] >= 0 && dt > 0 && dt < 10) {
    intervals_[eye].push_back(dt);
    if (intervals_[eye].size() > kIntervals) intervals_[eye].pop_front();
  }
  last_time_[eye] = f.stamp.time;
  newest_ = std::max(newest_, f.stamp.time);
  q.push_back(std::move(f));
  while (q.size() > options_.max_queue) {
    q.pop_front();
    ++dropped_;
  }
  drop_stale();
}

void StereoPairer::drop_stale() {
  for (auto* q : {&left_, &right_})
    while (!q->empty() && q->front().stamp.time < newest_ - options_.max_age) {
      q->pop_front();
      ++dropped_;
    }
}

std::optional<StereoPair> StereoPairer::pop() {
  // Newest first: the best pair is the most recent one, whatever came before it.
  std::optional<std::pair<std::size_t, std::size_t>> best;
  double best_time = -1e300;
  const double tol = tolerance();
  for (std::size_t i = 0; i < left_.size(); ++i)
    for (std::size_t j = 0; j < right_.size(); ++j) {
      const StampedFrame &l = left_[i], &r = right_[j];
      const double dt = std::abs(l.stamp.time - r.stamp.time);
      const bool same_seq = l.stamp.seq >= 0 && l.stamp.seq == r.stamp.seq && dt <= options_.max_age;
      if (!same_seq && dt > tol) continue;
      const double t = std::min(l.stamp.time, r.stamp.time);
      if (!best || t > best_time) {
        best = std::make_pair(i, j);
        best_time = t;
      }
    }
  if (!best) return std::nullopt;
  StereoPair p{std::move(left_[best->first]), std::move(right_[best->second])};
  ++pairs_;
  dropped_ += best->first + best->second;  // the older frames of both eyes will never pair better
  left_.erase(left_.begin(), left_.begin() + static_cast<std::ptrdiff_t>(best->first) + 1);
  right_.erase(right_.begin(), right_.begin() + static_cast<std::ptrdiff_t>(best->second) + 1);
  return p;
}

}  // namespace cgpip::robot_bridge
