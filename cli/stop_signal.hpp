#pragma once
// SIGINT and SIGTERM as a flag that long-running commands poll, so they stop cleanly.

#include <atomic>

namespace cgpip {

// Installs the handlers on first use; the flag becomes true at the first signal.
const std::atomic<bool>& stop_requested();

}  // namespace cgpip
