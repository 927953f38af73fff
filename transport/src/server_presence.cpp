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

}  // namespace

ServerPresence::ServerPresence(dds_entity_t participant, const std::string& database, std::chrono::milliseconds look) {
  const Qos qos = presence_qos();
  reader_ = reader(participant, &cgpip_msg_ServerInfo_desc, kServerTopic, qos.get());
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  std::random_device entropy;
  std::string id = std::string(host).substr(0, 32) + "-" + std::to_string(getpid()) + "-" + std::to_string(entropy());
  const auto end = std::chrono::steady_clock::now() + look;
  do {
    std::string other;
    take_each<cgpip_msg_ServerInfo, 4>(reader_, [&](const cgpip_msg_ServerInfo& m, const dds_sample_info_t& info) {
      if (info.valid_data && info.instance_state == DDS_IST_ALIVE && m.version == kProtocolVersion && other.empty())
        other = "host " + printable(m.host) + ", pid " + std::to_string(m.pid) + ", database " + printable(m.database);
    });
    if (!other.empty()) {
      dds_delete(reader_);
      throw std::runtime_error("another cgpip server is serving this DDS domain (" + other +
                               "); stop it, or give this one another --domain");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  } while (std::chrono::steady_clock::now() < end);
  writer_ = writer(participant, &cgpip_msg_ServerInfo_desc, kServerTopic, qos.get());
  cgpip_msg_ServerInfo me{};
  me.version = kProtocolVersion;
  me.server = id.data();
  me.host = host;
  me.pid = getpid();
  std::string db = database;
  me.database = db.data();
  dds_write(writer_, &me);
}

ServerPresence::~ServerPresence() {
  dds_delete(writer_);
  dds_delete(reader_);
}

}  // namespace cgpip::transport::detail
