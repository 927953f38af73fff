#pragma once
// One timestamped line per event on stderr, from any thread: what long-running commands print.

#include <string>

namespace cgpip {

void log_event(const std::string& who, const std::string& line);

}  // namespace cgpip
