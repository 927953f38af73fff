#pragma once
// Stand-in (see ../../README.md): yarp::os::Stamp, a frame's count and time.
namespace yarp::os {
class Stamp {
 public:
  Stamp() = default;
  Stamp(int count, double time) : count_(count), time_(time) {}
  int getCount() const { return count_; }
  double getTime() const { return time_; }
  bool isValid() const { return time_ > 0; }

 private:
  int count_ = 0;
  double time_ = 0;
};
}  // namespace yarp::os
