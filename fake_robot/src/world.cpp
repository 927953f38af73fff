#include "cgpip/fake_robot/world.hpp"

#include <algorithm>
#include <set>

namespace cgpip::fake_robot {

using cgpip::yarp::Bottle;
using cgpip::yarp::Value;

std::string word(const Value& v) {
  if (v.is_string()) return v.as_string();
  if (v.is_vocab()) return cgpip::yarp::vocab_text(v.as_vocab());
  return v.to_text();
}

namespace {
// YARP's yarp::os::Value::asDouble: any number, and 0 for anything else (MoBeE reads missing arguments as 0 too).
double number(const Bottle& b, std::size_t i) {
  if (i >= b.size() || !b[i].is_number()) return 0.0;
  return b[i].as_double();
}

const std::set<std::string> kShapes{"sph", "cyl", "box", "ssph", "scyl", "sbox"};

Bottle many(std::initializer_list<const char*> lines) {
  Bottle b;
  b.add(cgpip::yarp::vocab("many"));
  for (const char* l : lines) b.add(std::string(l));
  return b;
}
}  // namespace

// ---------------------------------------------------------------- World

std::string World::read_name(const Bottle& c, std::size_t& n) {
  if (n >= c.size()) return "";
  const Value& v = c[n];
  // getName: a string longer than 4 characters is a name; a shape word followed by a number is "shape<N>".
  const std::string w = word(v);
  if (!(v.is_string() && w.size() > 4) && kShapes.count(w) && n + 1 < c.size() && c[n + 1].is_integer()) {
    const std::string name = w + std::to_string(c[n + 1].as_int64());
    n += 2;
    return name;
  }
  ++n;
  return w;
}

WorldObject* World::find_locked(const std::string& name) {
  auto it = std::find_if(objects_.begin(), objects_.end(), [&](const WorldObject& o) { return o.name == name; });
  return it == objects_.end() ? nullptr : &*it;
}

Bottle World::handle(const Bottle& c) {
  std::lock_guard lock(mutex_);
  Bottle reply;
  if (c.empty()) return reply;  // MoBeE ignores empty commands (it replies nothing)
  const std::string cmd = word(c[0]);
  if (cmd == "help") {
    return many(
        {"\nMoBeE world interface, arguments within brackets: \n", "ls: list objects",
         "mk sph [radius] [xpos] [ypos] [zpos]: create sphere",
         "mk cyl [radius] [height] [xpos] [ypos] [zpos]: create sphere",
         "mk box [xsize] [ysize] [zsize] [xpos] [ypos] [zpos]: create sphere",
         "set [objectname] [xpos] [ypos] [zpos]: set object location (m)",
         "def [objectname] [targ/obs]: set object class to target or obstacle", "get [objectname]: return object state",
         "rot [objectname] [xrot] [yrot] [zrot]: set object rotation (degrees)",
         "rot [objectname] [1*9 rotation matrix]: set object rotation cosine matrix",
         "rm [objectname]: remove object (persistent objects cannot be removed)",
         "clr: remove all but persistent objects from the world, and reset object counters",
         "grab [objectname] [robotname] [markername]: attach object to robot marker",
         "grab [objectname] [robotname]: detach object from robot", "\niCub simulator synchronization commands:",
         "sim [objectname] [xpos] [ypos] [zpos] [xrot] [yrot] [zrot]: set rototranslation as returned in iCubSim "
         "coordinates",
         "srun [period]: run iCubSim synchronization thread", "sstp: stop iCubSim synchronization thread",
         "sync: do one iCubSim synchronization step"});
  }
  std::size_t n = 1;
  if (cmd == "ls") {
    for (const auto& o : objects_) reply.add(o.name);
    return reply;
  }
  if (cmd == "mk") {
    const std::string shape = n < c.size() ? word(c[n]) : "";
    ++n;
    const std::size_t dims = shape == "sph" || shape == "ssph" ? 1 : shape == "cyl" || shape == "scyl" ? 2 : 3;
    if (!kShapes.count(shape)) {
      reply.add("MK ERROR: Unknown geometry... use '(s)sph', '(s)cyl', or '(s)box'");
      return reply;
    }
    WorldObject o;
    o.shape = shape;
    for (std::size_t i = 0; i < dims; ++i) o.size.push_back(number(c, n++));
    o.position = {number(c, n), number(c, n + 1), number(c, n + 2)};
    o.name = shape + std::to_string(++counters_[shape]);
    objects_.push_back(o);
    reply.add(o.name);
    return reply;
  }
  if (cmd == "clr") {
    objects_.clear();
    counters_.clear();
    reply.add("Removed all world objects");
    return reply;
  }
  if (cmd == "sstp" || cmd == "sync") {
    reply.add("ok");
    return reply;
  }
  if (cmd == "srun") {
    reply.add(c.size() == 2 ? "ok" : "Please provide the refresh period for the synchronization thread in seconds");
    return reply;
  }
  const std::set<std::string> object_commands{"set", "def", "get", "rot", "rm", "grab", "sim"};
  if (!object_commands.count(cmd)) {
    reply.add("Unknown RPC command");
    return reply;
  }
  // getObject: every object command first says whether the object exists.
  const std::string name = read_name(c, n);
  WorldObject* o = find_locked(name);
  reply.add("Object " + name + (o ? " found." : " not found."));
  if (!o) return reply;
  if (cmd == "set") {
    o->position = {number(c, n), number(c, n + 1), number(c, n + 2)};
    ++o->sets;
    reply.add("Set Cartesian position of object.");
  } else if (cmd == "def") {
    const std::string type = n < c.size() ? word(c[n]) : "";
    if (type == "obs") {
      o->type = "obs";
      reply.add("Changed object type to 'obstacle'.");
    } else if (type == "tgt") {
      o->type = "tgt";
      reply.add("Changed object type to 'target'.");
    } else if (type == "gho") {
      o->type = "gho";
      reply.add("Changed object type to 'ghost'.");
    } else {
      reply.add("Unknown definition, use 'obs' or 'tgt'.");
    }
  } else if (cmd == "get") {
    // QMatrix4x4::data(): column-major; rotation is identity (this world model does not rotate objects).
    const double t[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, o->position.x(), o->position.y(), o->position.z(), 1};
    for (double x : t) reply.add(x);
  } else if (cmd == "rot") {
    reply.add(c.size() - n == 3 ? "Set rotation (about x,y,z in degrees)." : "Set full rotation matrix.");
  } else if (cmd == "rm") {
    objects_.erase(objects_.begin() + (o - objects_.data()));
    reply.add("Removed object");
  } else if (cmd == "grab") {
    reply.add("Robot not found.");
  } else if (cmd == "sim") {
    if (c.size() - n != 6) reply.add("parseSimRTBottle: invalid number of arguments supplied");
  }
  return reply;
}

std::vector<WorldObject> World::objects() const {
  std::lock_guard lock(mutex_);
  return objects_;
}

std::optional<WorldObject> World::object(const std::string& name) const {
  std::lock_guard lock(mutex_);
  for (const auto& o : objects_)
    if (o.name == name) return o;
  return std::nullopt;
}

std::optional<WorldObject> World::target() const {
  std::lock_guard lock(mutex_);
  for (const auto& o : objects_)
    if (o.type == "tgt") return o;
  return std::nullopt;
}

// ---------------------------------------------------------------- Hand

const std::vector<std::string>& Hand::markers() {
  static const std::vector<std::string> m{"right_hand", "right_handpalm", "right_elbow"};
  return m;
}

void Hand::step(double dt, const std::optional<Eigen::Vector3d>& target) {
  std::lock_guard lock(mutex_);
  const Eigen::Vector3d goal = target.value_or(rest_);
  const Eigen::Vector3d delta = goal - position_;
  const double d = delta.norm(), reach = speed_ * std::max(0.0, dt);
  moving_ = d > 1e-4;
  position_ = d <= reach ? goal : Eigen::Vector3d(position_ + delta / d * reach);
}

Eigen::Vector3d Hand::position() const {
  std::lock_guard lock(mutex_);
  return position_;
}

bool Hand::moving() const {
  std::lock_guard lock(mutex_);
  return moving_;
}

Bottle Hand::handle(const Bottle& c) {
  Bottle reply;
  const std::string cmd = c.empty() ? "" : word(c[0]);
  if (cmd == "list" || cmd == "getn") {
    if (cmd == "getn") reply.add(16);  // the missing break in MoBeE: the joint count, then the list
    for (const auto& m : markers()) reply.add(m);
    return reply;
  }
  if (cmd == "get") {
    const std::string marker = c.size() > 1 ? word(c[1]) : "";
    const Eigen::Vector3d hand = position();
    Eigen::Vector3d p;
    if (marker == "right_hand" || marker == "right_handpalm") {
      p = hand;
    } else if (marker == "right_elbow") {
      p = (Eigen::Vector3d(0.0, -0.11, 0.28) + hand) / 2;  // halfway from the shoulder: a rough elbow
    } else {
      reply.add("Handler encountered a problem :-(");
      return reply;
    }
    // The palm's normal: the simulated hand always holds its palm down.
    for (double x : {p.x(), p.y(), p.z(), 0.0, 0.0, -1.0}) reply.add(x);
    return reply;
  }
  if (cmd == "stpd") {
    reply.add(moving() ? 0 : 1);
    return reply;
  }
  reply.add("Unknown RPC command");
  return reply;
}

// ---------------------------------------------------------------- Grasper

Bottle Grasper::handle(const Bottle& c) {
  Bottle reply;
  const std::string cmd = c.empty() ? "" : word(c[0]);
  std::lock_guard lock(mutex_);
  if (cmd == "pre") {
    state_ = "pregrasp";
    reply.add("OK");
  } else if (cmd == "cls") {
    state_ = "closed";
    reply.add("OK");
  } else if (cmd == "opn") {
    state_ = "open";
    reply.add("OK");
  } else if (cmd == "traj" || cmd == "set" || cmd == "load") {
    reply.add("FAIL");  // the simulated hand has no trajectories to change
  } else if (cmd == "get") {
    // No trajectory: an empty list of poses.
  } else if (cmd == "help") {
    reply =
        many({"Grasp Controller: \n", "pre [duration]: perform pregrasp for DURATION seconds.\n",
              "cls [speed] [duration] [maxpid]: close with SPEED (angles per \n    second) for DURATION seconds, with "
              "proportion MAXPID (0 - 1)\n    squeezing force.\n",
              "opn [speed] [duration] [maxpid]: open with SPEED (angles per \n    second) for DURATION seconds, with "
              "proportion MAXPID (0 - 1)\n    opening force.\n"});
  } else {
    reply.add("Unknown Command. Type help for more information.");
  }
  return reply;
}

std::string Grasper::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

}  // namespace cgpip::fake_robot
