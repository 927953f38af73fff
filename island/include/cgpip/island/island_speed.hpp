#pragma once
// How fast an island's thread computes, in a unit that does not depend on the job it works on: the cost
// table's estimate (function_costs.hpp, measured on one machine) of a fixed set of calls, over the wall time
// those calls take here and now. An island's evaluations per second say little of its machine, because they
// swing fivefold with the functions its lineage happens to use; this says how much work the island gets done
// per second, so the server can share islands between jobs by speed rather than by count (cluster.hpp).

#include <cmath>

namespace cgpip {

// Runs each function of a fixed set on a fixed 320x240 plane, kRounds times, and returns the median round's
// estimated microseconds over measured microseconds: about 1 on the cost table's machine, 0.5 on a machine (or
// a core shared by two threads) that takes twice as long. A few milliseconds per round there. Wall time, not CPU
// time, so that an island that shares its core with another counts for half.
double measure_island_speed();
inline constexpr int kIslandSpeedRounds = 5;
// The most a heartbeat may claim: a thousand times the table's machine.
inline constexpr double kMaxIslandSpeed = 1000;
// Whether a reported speed is one an island can have: finite and in [0, kMaxIslandSpeed] (0: not measured).
inline bool possible_island_speed(double speed) {
  return std::isfinite(speed) && speed >= 0 && speed <= kMaxIslandSpeed;
}

}  // namespace cgpip
