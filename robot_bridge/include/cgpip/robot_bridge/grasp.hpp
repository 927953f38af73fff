#pragma once
// The grasp reflex of thesis chapter 5 (ROBOT-INTERFACES.md 2c, 2d): while an object is the target, poll the hand marker
// (`get right_hand` on /MoBeE/right_arm/rpc, reply `x y z nx ny nz`); when the hand comes within `distance` of
// the object, send `cls` to the grasper (/<robot>/right_arm/grasp) once. When the object stops being the target
// (or release() is called) and the hand was closed, send `opn`. MoBeE moves the hand toward targets itself; the
// bridge only closes it.

#include <optional>
#include <string>

#include <Eigen/Core>

#include "cgpip/robot_bridge/rpc.hpp"

namespace cgpip::robot_bridge {

struct GraspOptions {
  double distance = 0.05;      // m between the hand marker and the object's centre
  double poll_interval = 0.1;  // s between two `get right_hand`
  std::string marker = "right_hand";
};

class Grasp {
 public:
  Grasp(Rpc hand, Rpc grasper, GraspOptions options = {}, Log log = {});

  // Call every cycle with the current target (filter name and position), or nullopt for none.
  void update(const std::optional<std::pair<std::string, Eigen::Vector3d>>& target, double now);
  // `opn` if closed (the control port's release, or the bridge stopping).
  void release(const std::string& why);

  bool closed() const { return closed_; }
  std::optional<Eigen::Vector3d> hand() const { return hand_; }
  std::optional<double> distance() const { return distance_; }

 private:
  bool send(const char* command);
  void log(const std::string& line) const {
    if (log_) log_(line);
  }
  Rpc hand_rpc_, grasper_;
  GraspOptions options_;
  Log log_;
  std::string target_;  // the filter whose object is (or was last) the target
  bool closed_ = false;
  double last_poll_ = -1e300;
  std::optional<Eigen::Vector3d> hand_;
  std::optional<double> distance_;
};

}  // namespace cgpip::robot_bridge
