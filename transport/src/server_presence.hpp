#pragma once
// One server per DDS domain: a server announces itself (transient-local, so a later server reads it,
// and with a liveliness lease, so a killed server stops counting within a second) and refuses to start
// when another live server is announced. It keeps watching after that: two servers that started together,
// or that could not see each other across a network partition, find each other once discovery does, and
// the newer one (by start time; by id when they started in the same nanosecond) steps down.

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include <dds/dds.h>

namespace cgpip::transport::detail {

class ServerPresence {
 public:
  // Looks for other servers for `look` and throws std::runtime_error naming the first one found;
  // otherwise announces this one until destroyed.
  ServerPresence(dds_entity_t participant, const std::string& database, std::chrono::milliseconds look);
  ~ServerPresence();
  ServerPresence(const ServerPresence&) = delete;
  ServerPresence& operator=(const ServerPresence&) = delete;

  // A live server that started before this one ("host ..., pid ..., database ..."), when there is one: this
  // server must then stop serving. Reads what discovery brought since the last call; call it now and then.
  std::optional<std::string> older_rival();

 private:
  struct Rival {
    std::uint64_t started = 0;
    std::string description;
  };
  dds_entity_t reader_ = 0, writer_ = 0;
  std::string id_;
  std::uint64_t started_ = 0;
  std::map<std::string, Rival> rivals_;  // live servers seen, by id; at most kMaxRivals
};

}  // namespace cgpip::transport::detail
