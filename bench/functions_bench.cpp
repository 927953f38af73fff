// Time of every function of the table on one 320x240 CV_32FC1 image, with typical and largest
// neighbourhood genes: which functions dominate evaluation time.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "cgpip/functions/function_set.hpp"

using namespace cgpip;

namespace {

double microseconds_per_call(const FunctionInfo& f, const cv::Mat& a, const cv::Mat& b, const NodeParams& p) {
  int calls = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double elapsed = 0;
  do {
    cv::Mat out = f.impl(a, b, p);
    ++calls;
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } while (elapsed < 0.05 && calls < 2000);
  return 1e6 * elapsed / calls;
}

}  // namespace

int main() {
  cv::setNumThreads(1);
  cv::RNG rng(1);
  cv::Mat a(240, 320, CV_32FC1), b(240, 320, CV_32FC1);
  rng.fill(a, cv::RNG::UNIFORM, 0, 255);
  rng.fill(b, cv::RNG::UNIFORM, 0, 255);
  NodeParams typical{40.0, 3, 5, 4, 2}, largest{255.0, 16, 16, 16, 8};
  std::printf("%-16s %12s %12s   (microseconds per call on 320x240, one thread)\n", "function", "typical", "largest");
  struct Row {
    std::string name;
    double typical, largest;
  };
  std::vector<Row> rows;
  for (const FunctionInfo& f : function_set()) {
    if (!f.impl) continue;
    rows.push_back(
        {std::string(f.name), microseconds_per_call(f, a, b, typical), microseconds_per_call(f, a, b, largest)});
  }
  std::sort(rows.begin(), rows.end(), [](const Row& x, const Row& y) { return x.largest > y.largest; });
  double sum = 0;
  for (const Row& r : rows) {
    std::printf("%-16s %12.1f %12.1f\n", r.name.c_str(), r.typical, r.largest);
    sum += r.typical;
  }
  std::printf("mean over functions (typical genes): %.1f us\n", sum / static_cast<double>(rows.size()));
  return 0;
}
