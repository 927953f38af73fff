#pragma once
// A minimal yarpserver for tests and `cgpip sim`: the legacy text protocol of the real server
// (NAME_SERVER prefix, CRLF replies ending in "*** end of message", `[ok]` for announce), on a TCP port.
//   register NAME [CARRIER [IP [PORT [TYPE]]]]  ("..." or a port <= 0 lets the server choose:
//                                                tcp, the client's address, the next free port)
//   query NAME, unregister NAME, set/get NAME PROP [V...], announce NAME, list, gc
// It also answers over the text_ack carrier (CONNACK, "d", command line, reply, <ACK>), and over tcp, where each
// command is a Bottle, as YARP's NetworkBase::write sends one to the server's own port /root: `bot list` and
// `bot query NAME` then answer as Bottles (what `yarp clean` reads), other commands as their text lines.

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "cgpip/yarp/bottle.hpp"
#include "cgpip/yarp/name_client.hpp"
#include "cgpip/yarp/socket.hpp"

namespace cgpip::yarp {

class NameServer {
 public:
  struct Options {
    std::string host = "127.0.0.1";
    int port = 0;        // 0: any free port
    int first_port = 0;  // first port handed out to registrations; 0: the server's port + 2, as yarpserver
  };
  explicit NameServer(Options options);
  NameServer() : NameServer(Options{}) {}
  ~NameServer();
  NameServer(const NameServer&) = delete;
  NameServer& operator=(const NameServer&) = delete;

  // What peers may store: registrations, properties per port, values per property (each line is bounded too).
  static constexpr std::size_t kMaxRegistrations = 4096, kMaxPropertiesPerPort = 64, kMaxPropertyValues = 64;

  int port() const { return listener_.port(); }
  // Connections being served right now.
  std::size_t open_connections() const {
    std::lock_guard lock(conn_mutex_);
    return open_.size();
  }
  const std::string& host() const { return options_.host; }
  NameServerAddress address() const { return {options_.host, port(), "yarp"}; }
  void stop();

  // One command (without the NAME_SERVER prefix) and its exact reply text; `remote_host` stands in
  // for "..." hosts. What the socket side uses, and testable without sockets.
  std::string apply(std::string_view command, const std::string& remote_host);
  std::optional<Contact> lookup(const std::string& name) const;
  // One command sent as a Bottle over tcp, and its reply.
  Bottle apply_bottle(const Bottle& command, const std::string& remote_host);

 private:
  void serve();
  void handle(Socket s);
  int allocate_port_locked(const std::string& host);
  static std::string registration_line(const Contact& c);

  Options options_;
  Listener listener_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
  mutable std::mutex mutex_;
  std::map<std::string, Contact> ports_;
  std::map<std::string, std::map<std::string, std::set<std::string>>> properties_;
  int next_port_ = 0;
  mutable std::mutex conn_mutex_;
  ConnectionThreads connections_;
  std::vector<Socket*> open_;
};

}  // namespace cgpip::yarp
