#include "cgpip/robot_bridge/grasp.hpp"

#include <sstream>

namespace cgpip::robot_bridge {

Grasp::Grasp(Rpc hand, Rpc grasper, GraspOptions options, Log log)
    : hand_rpc_(std::move(hand)), grasper_(std::move(grasper)), options_(std::move(options)), log_(std::move(log)) {}

bool Grasp::send(const char* command) {
  try {
    const cgpip::yarp::Bottle reply = grasper_(cgpip::yarp::Bottle{command});
    const bool ok = !reply.empty() && reply_word(reply[0]) == "OK";
    log(std::string("grasp: ") + command + " -> " + reply.to_text());
    return ok;
  } catch (const std::exception& e) {
    log(std::string("grasp: ") + command + " failed: " + e.what());
    return false;
  }
}

void Grasp::release(const std::string& why) {
  if (!closed_) return;
  log("grasp: releasing " + target_ + " (" + why + ")");
  send("opn");
  closed_ = false;  // even when opn failed: a hand we cannot reach is not kept "closed" for ever
}

void Grasp::update(const std::optional<std::pair<std::string, Eigen::Vector3d>>& target, double now) {
  if (!target) {
    release("no target");
    distance_.reset();
    return;
  }
  if (target->first != target_) {
    release("target changed");
    target_ = target->first;
  }
  if (closed_ || now - last_poll_ < options_.poll_interval) return;
  last_poll_ = now;
  try {
    const cgpip::yarp::Bottle r = hand_rpc_(cgpip::yarp::Bottle{"get", options_.marker});
    if (r.size() < 3 || !r[0].is_number() || !r[1].is_number() || !r[2].is_number()) {
      log("grasp: unexpected reply to get " + options_.marker + ": " + r.to_text());
      return;
    }
    hand_ = Eigen::Vector3d(r[0].as_double(), r[1].as_double(), r[2].as_double());
  } catch (const std::exception& e) {
    log("grasp: get " + options_.marker + " failed: " + e.what());
    return;
  }
  distance_ = (*hand_ - target->second).norm();
  if (*distance_ <= options_.distance) {
    std::ostringstream s;
    s.precision(3);
    s << "grasp: hand within " << *distance_ << " m of " << target_ << ", closing";
    log(s.str());
    closed_ = send("cls");
  }
}

}  // namespace cgpip::robot_bridge
