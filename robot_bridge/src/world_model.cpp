#include "cgpip/robot_bridge/world_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cgpip::robot_bridge {

namespace {
std::string xyz(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(4);
  s << std::fixed << p.x() << " " << p.y() << " " << p.z();
  return s.str();
}
}  // namespace

WorldModel::WorldModel(Rpc world, WorldModelOptions options, Log log)
    : world_(std::move(world)), options_(options), log_(std::move(log)) {}

std::optional<cgpip::yarp::Bottle> WorldModel::call(const cgpip::yarp::Bottle& request) {
  try {
    auto reply = world_(request);
    if (world_down_) log("/MoBeE/world answers again");
    world_down_ = false;
    return reply;
  } catch (const std::exception& e) {
    if (!world_down_)
      log("/MoBeE/world: " + request.to_text() + " failed: " + e.what() +
          " (further failures are not logged until it answers again)");
    world_down_ = true;
    return std::nullopt;
  }
}

void WorldModel::observe(const std::string& filter, const Eigen::Vector3d& p, double now) {
  auto it = objects_.find(filter);
  if (it == objects_.end()) it = objects_.emplace(filter, WorldObjectState{filter, {}, false, p, p, now, now, 0}).first;
  WorldObjectState& o = it->second;
  o.position = p;
  o.last_seen = now;
  if (o.name.empty()) {
    const auto failed = failed_mk_.find(filter);
    if (failed != failed_mk_.end()) {
      const double wait = std::min(options_.max_retry_interval,
                                   options_.min_interval * std::pow(2.0, std::min(failed->second.failures - 1, 30)));
      if (now - failed->second.last < wait) return;
    } else {
      log("first sight of " + filter + " at " + xyz(p));
    }
    const auto reply = call(cgpip::yarp::Bottle{"mk", "sph", options_.radius, p.x(), p.y(), p.z()});
    // MoBeE answers with the new object's name only; an error is a sentence ("MK ERROR: ...").
    if (!reply || reply->empty() || reply_word((*reply)[0]).empty() ||
        reply_word((*reply)[0]).find(' ') != std::string::npos) {
      Retry& r = failed_mk_[filter];
      if (++r.failures == 1)
        log("mk for " + filter + " failed" + (reply ? ": " + reply->to_text() : std::string()) +
            "; retrying at longer intervals, up to every " + std::to_string(options_.max_retry_interval).substr(0, 4) +
            " s, without logging each failure");
      r.last = now;
      return;
    }
    const int failures = failed != failed_mk_.end() ? failed->second.failures : 0;
    failed_mk_.erase(filter);
    o.name = reply_word((*reply)[0]);
    o.sent = p;
    o.last_sent = now;
    log("mk " + filter + " -> " + o.name +
        (failures ? " (after " + std::to_string(failures) + " failed attempts)" : std::string()));
    if (o.target) {
      const auto r = call(cgpip::yarp::Bottle{"def", o.name, "tgt"});
      log("def " + o.name + " tgt" + (r ? " -> " + r->to_text() : std::string()));
    }
    return;
  }
  send_set(o, now);
}

void WorldModel::send_set(WorldObjectState& o, double now) {
  if (o.name.empty() || now - o.last_sent < options_.min_interval) return;
  if ((o.position - o.sent).norm() <= options_.min_move) return;
  const auto reply = call(cgpip::yarp::Bottle{"set", o.name, o.position.x(), o.position.y(), o.position.z()});
  o.last_sent = now;  // also after a failure: retrying at frame rate would flood a struggling MoBeE
  if (!reply) return;
  o.sent = o.position;
  ++o.sets;
}

void WorldModel::remove(WorldObjectState& o, const char* why) {
  if (o.name.empty()) return;
  const auto reply = call(cgpip::yarp::Bottle{"rm", o.name});
  log("rm " + o.name + " (" + o.filter + ", " + why + ")" + (reply ? " -> " + reply->to_text() : std::string()));
  o.name.clear();
}

void WorldModel::update(double now, bool looked) {
  const double blind = !looked && last_update_ >= 0 ? std::max(0.0, now - last_update_) : 0;
  last_update_ = now;
  for (auto& [filter, o] : objects_) {
    o.last_seen += blind;
    if (o.name.empty()) continue;
    if (now - o.last_seen >= options_.forget_after) {
      remove(o, "unseen");
      continue;
    }
    send_set(o, now);
  }
}

void WorldModel::define(const std::string& filter, bool target) {
  auto it = objects_.find(filter);
  if (it == objects_.end()) it = objects_.emplace(filter, WorldObjectState{filter, {}, target, {}, {}, 0, 0, 0}).first;
  WorldObjectState& o = it->second;
  o.target = target;
  if (o.name.empty()) {
    log("def " + filter + (target ? " tgt" : " obs") + " (at its first sight)");
    return;
  }
  const auto r = call(cgpip::yarp::Bottle{"def", o.name, target ? "tgt" : "obs"});
  log("def " + o.name + (target ? " tgt" : " obs") + (r ? " -> " + r->to_text() : std::string()));
}

void WorldModel::forget(const std::string& filter) {
  auto it = objects_.find(filter);
  if (it == objects_.end()) return;
  remove(it->second, "filter removed");
  objects_.erase(it);
  failed_mk_.erase(filter);
}

void WorldModel::clear() {
  for (auto& [filter, o] : objects_) remove(o, "bridge stopping");
}

std::optional<WorldObjectState> WorldModel::object(const std::string& filter) const {
  auto it = objects_.find(filter);
  if (it == objects_.end()) return std::nullopt;
  return it->second;
}

std::vector<WorldObjectState> WorldModel::objects() const {
  std::vector<WorldObjectState> out;
  for (const auto& [f, o] : objects_) out.push_back(o);
  return out;
}

std::optional<WorldObjectState> WorldModel::target() const {
  for (const auto& [f, o] : objects_)
    if (o.target && !o.name.empty()) return o;
  return std::nullopt;
}

}  // namespace cgpip::robot_bridge
