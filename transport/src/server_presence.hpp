#pragma once
// One server per DDS domain: a server announces itself (transient-local, so a later server reads it,
// and with a liveliness lease, so a killed server stops counting within a second) and refuses to start
// when another live server is announced.

#include <chrono>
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

 private:
  dds_entity_t reader_ = 0, writer_ = 0;
};

}  // namespace cgpip::transport::detail
