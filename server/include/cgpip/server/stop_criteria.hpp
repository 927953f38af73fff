#pragma once
// When a job ends: a target fitness, a budget of evaluations, a wall-clock limit.

#include <cstdint>
#include <iomanip>
#include <sstream>
#include <string>

namespace cgpip {

// A job stops at whichever comes first. Zero means "no limit" for the budget and the time.
struct StopCriteria {
  double target_fitness = 0.0;            // stop once the best fitness is at or below this
  std::uint64_t max_evaluations = 20000;  // the thesis' cap for object detectors
  double time_limit_seconds = 0.0;
};

// The limits that stop a run, for the line that starts it: "budget 4000 evaluations" or "no evaluation budget" (0
// is no limit, which "budget 0 evaluations" would hide), then ", at most 240 s" with a time limit.
inline std::string describe_limits(const StopCriteria& s) {
  std::ostringstream o;
  if (s.max_evaluations > 0)
    o << "budget " << s.max_evaluations << " evaluations";
  else
    o << "no evaluation budget";
  if (s.time_limit_seconds > 0)
    o << ", at most " << std::fixed << std::setprecision(s.time_limit_seconds < 10 ? 1 : 0) << s.time_limit_seconds
      << " s";
  return o.str();
}

}  // namespace cgpip
