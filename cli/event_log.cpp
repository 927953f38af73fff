#include "event_log.hpp"

#include <ctime>
#include <iostream>
#include <mutex>

namespace cgpip {

void log_event(const std::string& who, const std::string& line) {
  static std::mutex mutex;
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%d %H:%M:%S", &local);
  std::lock_guard lock(mutex);
  std::cerr << stamp << " " << who << ": " << line << std::endl;
}

}  // namespace cgpip
