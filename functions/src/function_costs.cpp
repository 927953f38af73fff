#include "cgpip/functions/function_costs.hpp"

#include <algorithm>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "cgpip/functions/function_set.hpp"

namespace cgpip {

namespace {

struct MeasuredCost {
  std::string_view name;
  double typical_us, largest_us;  // genes {40, 3, 5, 4, 2} and {255, 16, 16, 16, 8}
};

// `bench_functions --table`, 2026-12-20, on the 2-core Xeon of RESULTS.md while a benchmark ran beside it: the
// CPU times are stable to within about a factor of 2 there, which is enough to rank programs. Rerun it on the
// target machine for better estimates.
constexpr MeasuredCost kMeasured[] = {
    {"canny", 2973, 2893},
    {"gabor2", 221, 2785},
    {"smoothBilateral", 2421, 2441},
    {"erode", 116, 2068},
    {"gabor", 1258, 1502},
    {"dilate", 128, 1448},
    {"localNormalize", 780, 1415},
    {"smoothMedian", 197, 1215},
    {"normalize", 910, 913},
    {"gauss2", 122, 661},
    {"unsharpen", 430, 464},
    {"localAvg", 104, 368},
    {"exp", 273, 285},
    {"smoothBlur", 257, 258},
    {"log", 272, 250},
    {"localMin", 105, 250},
    {"gaborDown", 458, 239},
    {"sobel", 259, 239},
    {"laplace", 225, 229},
    {"gauss", 216, 214},
    {"localMax", 72, 193},
    {"reScale", 194, 183},
    {"sobely", 241, 154},
    {"mul", 143, 144},
    {"absDiff", 133, 133},
    {"sobelx", 227, 130},
    {"addc", 122, 124},
    {"add", 117, 123},
    {"sub", 123, 121},
    {"mulc", 111, 107},
    {"subc", 106, 106},
    {"minValue", 88, 90},
    {"maxValue", 78, 79},
    {"sqrt", 71, 73},
    {"avg", 56, 57},
    {"minc", 54, 53},
    {"maxc", 51, 52},
    {"avgValue", 50, 50},
    {"max", 35, 38},
    {"threshold", 40, 37},
    {"thresholdbw", 36, 37},
    {"min", 38, 37},
    {"shiftLeft", 31, 32},
    {"shiftDown", 27, 27},
    {"const", 27, 26},
    {"shiftUp", 27, 26},
    {"shiftX", 17, 20},
    {"shiftXY", 17, 18},
    {"shiftY", 15, 16},
    {"shiftRight", 16, 15},
};

// The kernel size the typical genes give, and the largest.
constexpr double kTypicalKernel = 5, kLargestKernel = 16;

std::vector<const MeasuredCost*> costs_by_function() {
  std::vector<const MeasuredCost*> table;
  for (const FunctionInfo& f : function_set()) {
    const MeasuredCost* found = nullptr;
    for (const MeasuredCost& m : kMeasured)
      if (m.name == f.name) found = &m;
    table.push_back(found);
  }
  return table;
}

// The table's entry for each function of function_set(), by index; null where the table lacks it.
const MeasuredCost* measured(int function) {
  static const std::vector<const MeasuredCost*> table = costs_by_function();
  return table.at(static_cast<std::size_t>(function));
}

double mean_typical_us() {
  double sum = 0;
  for (const MeasuredCost& c : kMeasured) sum += c.typical_us;
  return sum / static_cast<double>(std::size(kMeasured));
}

}  // namespace

double estimated_call_us(int function, const NodeParams& p) {
  const FunctionInfo& f = function_info(function);
  if (!f.impl) return 0;
  const MeasuredCost* m = measured(function);
  // A function added after the table was measured costs the mean of the others until it is measured.
  static const double fallback_us = mean_typical_us();
  if (!m) return fallback_us;
  if (!(f.genes & (kGeneP1 | kGeneP2))) return m->typical_us;
  const double kernel = std::max(std::abs(p.p1), std::abs(p.p2));
  const double t = std::clamp((kernel - kTypicalKernel) / (kLargestKernel - kTypicalKernel), 0.0, 1.0);
  return m->typical_us + t * std::max(0.0, m->largest_us - m->typical_us);
}

bool has_measured_cost(int function) { return measured(function) != nullptr; }

}  // namespace cgpip
