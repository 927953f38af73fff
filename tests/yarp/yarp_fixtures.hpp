#pragma once
// Shared by the yarp and fake_robot tests: the real YARP 3.7.2 traffic in tests/data/yarp-3.7.2, and a
// "replay peer" that accepts one connection, sends a fixture's s2c bytes and records what the client
// sent, so a client's bytes can be compared with the real client's byte for byte.

#include <atomic>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "cgpip/yarp/socket.hpp"

namespace cgpip::yarp::test {

inline std::string fixture(const std::string& name) {
  const std::string path = std::string(CGPIP_SOURCE_DIR) + "/tests/data/yarp-3.7.2/" + name;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("missing fixture " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Numbers (ports) replaced by N, so replies of "the same form" compare equal.
inline std::string form(const std::string& text) { return std::regex_replace(text, std::regex("[0-9]+"), "N"); }

class ReplayPeer {
 public:
  explicit ReplayPeer(std::string reply) : listener_(Listener::bind("127.0.0.1", 0)), reply_(std::move(reply)) {
    thread_ = std::thread([this] {
      auto s = listener_.accept(Millis(5000));
      if (!s) return;
      s->set_timeout(Millis(3000));
      try {
        s->write_all(reply_);
        char buf[4096];
        for (;;) {
          // Read whatever comes until the client closes (or goes quiet).
          if (!s->wait_readable(Millis(3000))) break;
          s->read(buf, 1, "replay");
          captured_ += buf[0];
        }
      } catch (const std::exception&) {
      }
    });
  }
  ~ReplayPeer() {
    if (thread_.joinable()) thread_.join();
  }
  int port() const { return listener_.port(); }
  // Waits for the client to hang up, then returns all it sent.
  const std::string& captured() {
    if (thread_.joinable()) thread_.join();
    return captured_;
  }

 private:
  Listener listener_;
  std::string reply_;
  std::string captured_;
  std::thread thread_;
};

// Sends raw client bytes to a server and collects `want` bytes of its answer (or all until it closes).
inline std::string raw_exchange(int port, const std::string& c2s, std::size_t want = 0) {
  Socket s = Socket::connect("127.0.0.1", port, Millis(3000));
  s.write_all(c2s);
  s.shutdown_write();  // as the real client hangs up, the server sees EOF after the last command
  std::string got;
  char c;
  try {
    while (want == 0 || got.size() < want) {
      s.read(&c, 1, "reply");
      got += c;
    }
  } catch (const NetworkError&) {
  }
  return got;
}

}  // namespace cgpip::yarp::test
