#pragma once
// Mean, sample standard deviation, min and max of the figures of independent runs, for the result tables.

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include <nlohmann/json.hpp>

namespace cgpip::bench {

struct RunStats {
  double mean = 0, sd = 0, min = 0, max = 0;
  std::size_t n = 0;
};

inline RunStats run_stats(const std::vector<double>& v) {
  RunStats s;
  s.n = v.size();
  if (v.empty()) return s;
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(s.sd / static_cast<double>(v.size() - 1)) : 0;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  s.min = *lo, s.max = *hi;
  return s;
}

inline nlohmann::json to_json(const RunStats& s) {
  return {{"mean", s.mean}, {"std_dev", s.sd}, {"min", s.min}, {"max", s.max}, {"runs", s.n}};
}

}  // namespace cgpip::bench
