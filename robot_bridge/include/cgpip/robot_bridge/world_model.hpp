#pragma once
// What the bridge tells MoBeE's world model (ROBOT-INTERFACES.md 2b) about what each filter sees. Per filter NAME, one object:
//   unseen --first sight--> `mk sph R X Y Z`, keeps the name MoBeE returns (e.g. `sph1`), then `def NAME tgt`
//            if the filter is configured as a target (new MoBeE objects are obstacles already);
//   tracked --moves--> `set NAME X Y Z`, at most every min_interval and only when it moved more than min_move
//            from the last position sent (MoBeE re-plans on every set: flooding it helps nobody);
//   tracked --define(tgt|obs)--> `def NAME tgt|obs` (remembered for the next mk while unseen);
//   tracked --unseen for forget_after--> `rm NAME`, back to unseen.
// A failed mk (no reply, or not a name) is retried at a sighting after min_interval, then after twice as long
// each time, up to max_retry_interval, so that a MoBeE that is away is not flooded. The log says once that
// MoBeE fails, and once that it answers again, not every failure.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cgpip/robot_bridge/rpc.hpp"

namespace cgpip::robot_bridge {

struct WorldModelOptions {
  double radius = 0.03;             // m, of the sphere made for each object
  double min_interval = 0.2;        // s between two `set` of one object (5 Hz)
  double min_move = 0.005;          // m since the last position sent
  double forget_after = 2.0;        // s unseen before `rm`
  double max_retry_interval = 5.0;  // s, the longest wait between two mk of an object while they fail
};

struct WorldObjectState {
  std::string filter;
  std::string name;                                    // MoBeE's; empty while unseen
  bool target = false;                                 // configured or commanded
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // last observed
  Eigen::Vector3d sent = Eigen::Vector3d::Zero();      // last sent (mk or set)
  double last_seen = 0, last_sent = 0;
  std::size_t sets = 0;
};

class WorldModel {
 public:
  WorldModel(Rpc world, WorldModelOptions options = {}, Log log = {});

  // The filter saw its object at p (root frame, metres) at time now (s, any monotonic clock).
  void observe(const std::string& filter, const Eigen::Vector3d& p, double now);
  // Sends any pending `set` whose interval has passed, and `rm` for objects unseen for forget_after.
  // `looked`: whether frames were processed since the last update. Time without them (no stereo pair: a
  // camera away, or pairing failing) does not count as unseen: an object is forgotten only when the bridge
  // looked and did not see it.
  void update(double now, bool looked = true);
  // def tgt|obs: sent now if the object exists in MoBeE, else at its first sight.
  void define(const std::string& filter, bool target);
  // The filter was removed: `rm` its object (if any) and forget the filter.
  void forget(const std::string& filter);
  // `rm` every object (the bridge is stopping: MoBeE should not keep obstacles nobody updates).
  void clear();

  std::optional<WorldObjectState> object(const std::string& filter) const;
  std::vector<WorldObjectState> objects() const;
  // The first tracked object defined as target (in filter-name order), if any.
  std::optional<WorldObjectState> target() const;

 private:
  std::optional<cgpip::yarp::Bottle> call(const cgpip::yarp::Bottle& request);
  void send_set(WorldObjectState& o, double now);
  void remove(WorldObjectState& o, const char* why);
  void log(const std::string& line) const {
    if (log_) log_(line);
  }

  Rpc world_;
  WorldModelOptions options_;
  Log log_;
  std::map<std::string, WorldObjectState> objects_;
  double last_update_ = -1;
  struct Retry {
    double last = 0;   // time of the last failed mk
    int failures = 0;  // in a row
  };
  std::map<std::string, Retry> failed_mk_;  // by filter
  bool world_down_ = false;                 // the last call failed: further failures are not logged
};

}  // namespace cgpip::robot_bridge
