#include "server_presence.hpp"

#include <cstring>
#include <random>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include "cgpip/transport/detail/take_each.hpp"
#include "cgpip/transport/messages.hpp"
#include "cgpip_messages.h"
#include "dds_entities.hpp"
#include "qos.hpp"

namespace cgpip::transport::detail {

namespace {

constexpr const char* kServerTopic = "cgpip_server";

Qos presence_qos() {
  Qos q = heartbeat_qos();
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  return q;
}

// A field of another server's announcement, cut to a sane length: it is only ever printed.
std::string printable(const char* text) {
  if (!text) return "?";
  std::string s(text, strnlen(text, 256));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  return s;
}

std::string describe(const cgpip_msg_ServerInfo& m) {
  return "host " + printable(m.host) + ", pid " + std::to_string(m.pid) + ", database " + printable(m.database);
}

// Live servers remembered; more than a handful on one domain is already an attack.
constexpr std::size_t kMaxRivals = 64;

}  // namespace

ServerPresence::ServerPresence(dds_entity_t participant, const std::string& database, std::chrono::milliseconds look) {
  const Qos qos = presence_qos();
  reader_ = reader(participant, &cgpip_msg_ServerInfo_desc, kServerTopic, qos.get());
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  std::random_device entropy;
  id_ = std::string(host).substr(0, 32) + "-" + std::to_string(getpid()) + "-" + std::to_string(entropy());
  const auto end = std::chrono::steady_clock::now() + look;
  do {
    std::string other;
    take_each<cgpip_msg_ServerInfo, 4>(reader_, [&](const cgpip_msg_ServerInfo& m, const dds_sample_info_t& info) {
      if (info.valid_data && info.instance_state == DDS_IST_ALIVE && m.version == kProtocolVersion && other.empty())
        other = describe(m);
    });
    if (!other.empty()) {
      dds_delete(reader_);
      throw std::runtime_error("another cgpip server is serving this DDS domain (" + other +
                               "); stop it, or give this one another --domain");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  } while (std::chrono::steady_clock::now() < end);
  writer_ = writer(participant, &cgpip_msg_ServerInfo_desc, kServerTopic, qos.get());
  started_ = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
  cgpip_msg_ServerInfo me{};
  me.version = kProtocolVersion;
  me.server = id_.data();
  me.host = host;
  me.pid = getpid();
  std::string db = database;
  me.database = db.data();
  me.started = started_;
  dds_write(writer_, &me);
}

std::optional<std::string> ServerPresence::older_rival() {
  take_each<cgpip_msg_ServerInfo, 4>(reader_, [&](const cgpip_msg_ServerInfo& m, const dds_sample_info_t& info) {
    if (!m.server) return;
    const std::string id(m.server, strnlen(m.server, kMaxIdBytes + 1));
    if (id == id_ || id.size() > kMaxIdBytes) return;
    if (info.instance_state != DDS_IST_ALIVE) {
      rivals_.erase(id);  // stopped, or its lease ran out
    } else if (info.valid_data && m.version == kProtocolVersion && (rivals_.count(id) || rivals_.size() < kMaxRivals)) {
      rivals_[id] = Rival{m.started, describe(m)};
    }
  });
  for (const auto& [id, rival] : rivals_)
    if (rival.started < started_ || (rival.started == started_ && id < id_)) return rival.description;
  return std::nullopt;
}

ServerPresence::~ServerPresence() {
  dds_delete(writer_);
  dds_delete(reader_);
}

}  // namespace cgpip::transport::detail
