#pragma once
// The real YARP 3.7.2 and 4.0.0 traffic in tests/data/yarp-*/ for the yarp and fake_robot tests, and a
// "replay peer" that accepts one connection, sends a fixture's s2c bytes and records what the client
// sent, so a client's bytes can be compared with the real client's byte for byte.

#include <atomic>
#include <filesystem>
#include <regex>
#include <stdexcept>
#include <string>
#include <thread>

#include "cgpip/yarp/socket.hpp"
#include "support/files.hpp"

namespace cgpip::test {

// A capture of tests/data/<set>: "yarp-3.7.2" (the robot's release) or "yarp-4.0.0".
inline std::string fixture(const std::string& name, const std::string& set = "yarp-3.7.2") {
  const std::filesystem::path path = std::filesystem::path(CGPIP_SOURCE_DIR) / "tests/data" / set / name;
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error("missing fixture " + path.string());
  return read_file(path);
}

// Numbers (ports) replaced by N, so replies of "the same form" compare equal.
inline std::string form(const std::string& text) { return std::regex_replace(text, std::regex("[0-9]+"), "N"); }

class ReplayPeer {
 public:
  explicit ReplayPeer(std::string reply)
      : listener_(cgpip::yarp::Listener::bind("127.0.0.1", 0)), reply_(std::move(reply)) {
    thread_ = std::thread([this] {
      auto s = listener_.accept(cgpip::yarp::Millis(5000));
      if (!s) return;
      s->set_timeout(cgpip::yarp::Millis(3000));
      try {
        s->write_all(reply_);
        char buf[4096];
        for (;;) {
          // Read whatever comes until the client closes (or goes quiet).
          if (!s->wait_readable(cgpip::yarp::Millis(3000))) break;
          s->read(buf, 1, "replay");
          captured_ += buf[0];
        }
      } catch (const std::exception&) {}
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
  cgpip::yarp::Listener listener_;
  std::string reply_;
  std::string captured_;
  std::thread thread_;
};

// Sends raw client bytes to a server and collects `want` bytes of its answer (or all until it closes).
inline std::string raw_exchange(int port, const std::string& c2s, std::size_t want = 0) {
  cgpip::yarp::Socket s = cgpip::yarp::Socket::connect("127.0.0.1", port, cgpip::yarp::Millis(3000));
  s.write_all(c2s);
  s.shutdown_write();  // as the real client hangs up, the server sees EOF after the last command
  std::string got;
  char c;
  try {
    while (want == 0 || got.size() < want) {
      s.read(&c, 1, "reply");
      got += c;
    }
  } catch (const cgpip::yarp::NetworkError&) {}
  return got;
}

}  // namespace cgpip::test
