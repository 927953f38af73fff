#pragma once
// Waiting for something another thread, process or DDS participant does, bounded so a hang fails the test.

#include <chrono>
#include <thread>

namespace cgpip::test {

// Polls `done` every `poll` until it is true or `limit` has passed; returns whether it became true. It asks
// once more at the deadline, so a condition met during the last sleep still counts.
template <class Done>
bool eventually(Done&& done, std::chrono::milliseconds limit = std::chrono::seconds(10),
                std::chrono::milliseconds poll = std::chrono::milliseconds(10)) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= end) return done();
    std::this_thread::sleep_for(poll);
  }
  return true;
}

}  // namespace cgpip::test
