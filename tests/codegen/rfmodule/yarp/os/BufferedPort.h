#pragma once
// Stand-in (see ../../README.md): yarp::os::BufferedPort<T>. No networking: open() files the port under its name
// in test_ports(), where a test puts what arrives (inbox) and finds what was written (written).
#include <deque>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "yarp/os/Stamp.h"

namespace yarp::os {

inline std::map<std::string, void*>& test_ports() {
  static std::map<std::string, void*> ports;
  return ports;
}

template <class T>
class BufferedPort {
 public:
  ~BufferedPort() { close(); }
  bool open(const std::string& name) {
    name_ = name;
    test_ports()[name] = this;
    return true;
  }
  // The next image that arrived, with its envelope; nullptr when none is left (a real port would wait).
  T* read(bool /*shouldWait*/ = true) {
    if (inbox.empty()) return nullptr;
    current_ = std::move(inbox.front().first);
    envelope_ = inbox.front().second;
    inbox.pop_front();
    return &current_;
  }
  bool getEnvelope(Stamp& s) {
    s = envelope_;
    return true;
  }
  T& prepare() { return prepared_; }
  bool setEnvelope(Stamp& s) {
    outgoing_ = s;
    return true;
  }
  void write(bool /*forceStrict*/ = false) { written.emplace_back(prepared_, outgoing_); }
  void interrupt() {}
  void close() {
    if (!name_.empty()) test_ports().erase(name_);
    name_.clear();
  }

  std::deque<std::pair<T, Stamp>> inbox;
  std::vector<std::pair<T, Stamp>> written;

 private:
  std::string name_;
  T current_, prepared_;
  Stamp envelope_, outgoing_;
};
}  // namespace yarp::os
