#include "cgpip/island/island_speed.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cgpip/functions/function_costs.hpp"
#include "cgpip/functions/function_set.hpp"

namespace cgpip {

namespace {

// Common, moderately costly functions of the table (no canny or bilateral filter, whose 2-3 ms alone would
// lengthen every round): neighbourhood filters, arithmetic and a global normalisation.
constexpr std::array kProbe = {"sobel",     "localAvg", "smoothBlur", "gauss2",       "exp",
                               "unsharpen", "localMin", "dilate",     "smoothMedian", "normalize"};

}  // namespace

double measure_island_speed() {
  cv::Mat plane(240, 320, CV_32FC1), other(240, 320, CV_32FC1);
  cv::RNG rng(7);
  rng.fill(plane, cv::RNG::UNIFORM, 0.0, 255.0);
  rng.fill(other, cv::RNG::UNIFORM, 0.0, 255.0);
  const NodeParams genes{40, 3, 5, 4, 2};  // the table's typical genes
  std::vector<const FunctionInfo*> calls;
  double estimated_us = 0;
  for (const char* name : kProbe) {
    const std::optional<int> f = find_function(name);
    if (!f || !function_info(*f).impl || !has_measured_cost(*f))
      throw std::logic_error(std::string("measure_island_speed: no measured function ") + name);
    calls.push_back(&function_info(*f));
    estimated_us += estimated_call_us(*f, genes);
  }
  std::array<double, kIslandSpeedRounds> ratios{};
  for (double& ratio : ratios) {
    const auto t0 = std::chrono::steady_clock::now();
    for (const FunctionInfo* info : calls) info->impl(plane, other, genes);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    ratio = estimated_us / std::max(us, 1.0);
  }
  std::nth_element(ratios.begin(), ratios.begin() + kIslandSpeedRounds / 2, ratios.end());
  return ratios[kIslandSpeedRounds / 2];
}

}  // namespace cgpip
