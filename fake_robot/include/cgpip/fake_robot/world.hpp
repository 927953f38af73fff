#pragma once
// The simulator's RPC services, as plain objects that turn a request Bottle into MoBeE's or LEOGrasper's reply
// Bottle (testable without sockets; the Simulator puts them behind ports):
//   - World: MoBeE's /MoBeE/world (kailfrank/MoBeE worldRpcInterface.cpp, ROBOT-INTERFACES.md 2b). The replies are MoBeE's own
//     strings: `mk sph R X Y Z` -> "sph1"; `set`/`def`/`get`/`rm` first say "Object <name> found." (or
//     "... not found." and nothing else), then "Set Cartesian position of object.", "Changed object type to
//     'target'.", the 16 doubles of the 4x4 pose (column-major, QMatrix4x4::data()), "Removed object"; `ls` lists
//     names; `clr` -> "Removed all world objects" and resets the counters; `help` -> [many] and the help lines;
//     anything else -> "Unknown RPC command". An object is one token (`sph1`) or two (`sph 1`), as getName reads it.
//   - Hand: /MoBeE/<part>/rpc of the right arm (controllerRpcInterface.cpp, ROBOT-INTERFACES.md 2c): `list` -> marker names,
//     `get right_hand` -> x y z nx ny nz, `stpd THR` -> 1/0. The simulated hand moves at a fixed speed toward the
//     world object defined as `tgt` (the first, if several), and back to its rest position when there is none.
//   - Grasper: LEOGrasper's /<robot>/<part>/grasp (ROBOT-INTERFACES.md 2d): `pre`, `cls`, `opn` -> "OK", `help`, else
//     "Unknown Command. Type help for more information.".

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cgpip/yarp/bottle.hpp"

namespace cgpip::fake_robot {

// The text of a command word, whether it arrived as a string (text carriers, `yarp rpc`) or a vocab.
std::string word(const cgpip::yarp::Value& v);

struct WorldObject {
  std::string name;
  std::string shape;         // sph, cyl, box (or ssph, scyl, sbox)
  std::vector<double> size;  // R | R H | SX SY SZ
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::string type = "obs";  // obs, tgt, gho: new objects are obstacles, as in MoBeE
  std::uint64_t sets = 0;    // how many `set` commands it got
};

class World {
 public:
  cgpip::yarp::Bottle handle(const cgpip::yarp::Bottle& command);
  std::vector<WorldObject> objects() const;
  std::optional<WorldObject> object(const std::string& name) const;
  // The first object defined as a target, if any.
  std::optional<WorldObject> target() const;

 private:
  // Reads the object name at items[n] (one or two tokens); advances n.
  static std::string read_name(const cgpip::yarp::Bottle& command, std::size_t& n);
  WorldObject* find_locked(const std::string& name);

  mutable std::mutex mutex_;
  std::vector<WorldObject> objects_;  // in creation order, as `ls` lists them
  std::map<std::string, int> counters_;
};

class Hand {
 public:
  Hand(Eigen::Vector3d rest, double speed) : rest_(rest), position_(rest), speed_(speed) {}
  // Advances the hand by dt seconds toward `target` (or its rest position).
  void step(double dt, const std::optional<Eigen::Vector3d>& target);
  Eigen::Vector3d position() const;
  bool moving() const;
  cgpip::yarp::Bottle handle(const cgpip::yarp::Bottle& command);
  static const std::vector<std::string>& markers();

 private:
  mutable std::mutex mutex_;
  Eigen::Vector3d rest_, position_;
  double speed_;
  bool moving_ = false;
};

class Grasper {
 public:
  cgpip::yarp::Bottle handle(const cgpip::yarp::Bottle& command);
  std::string state() const;  // open, pregrasp, closed

 private:
  mutable std::mutex mutex_;
  std::string state_ = "open";
};

}  // namespace cgpip::fake_robot
