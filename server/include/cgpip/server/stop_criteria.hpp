#pragma once
// When a job ends: a target fitness, a budget of evaluations, a wall-clock limit.

#include <cstdint>

namespace cgpip {

// A job stops at whichever comes first. Zero means "no limit" for the budget and the time.
struct StopCriteria {
  double target_fitness = 0.0;            // stop once the best fitness is at or below this
  std::uint64_t max_evaluations = 20000;  // the thesis' cap for object detectors
  double time_limit_seconds = 0.0;
};

}  // namespace cgpip
