// Time of every function of the table on one 320x240 CV_32FC1 image, with typical and largest
// neighbourhood genes: which functions dominate evaluation time. The time is the thread's CPU time, the median of
// 5 repetitions, so that other work on a shared machine inflates it little.
// --table prints the rows of functions/src/function_costs.cpp, the costs the time objective estimates with.

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "cgpip/functions/function_set.hpp"

using namespace cgpip;

namespace {

double thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double microseconds_per_call(const FunctionInfo& f, const cv::Mat& a, const cv::Mat& b, const NodeParams& p) {
  std::vector<double> repetitions;
  for (int r = 0; r < 5; ++r) {
    int calls = 0;
    const double t0 = thread_seconds();
    double elapsed = 0;
    do {
      cv::Mat out = f.impl(a, b, p);
      ++calls;
      elapsed = thread_seconds() - t0;
    } while (elapsed < 0.02 && calls < 1000);
    repetitions.push_back(1e6 * elapsed / calls);
  }
  std::nth_element(repetitions.begin(), repetitions.begin() + 2, repetitions.end());
  return repetitions[2];
}

}  // namespace

int main(int argc, char** argv) {
  const bool table = argc > 1 && std::strcmp(argv[1], "--table") == 0;
  cv::setNumThreads(1);
  cv::RNG rng(1);
  cv::Mat a(240, 320, CV_32FC1), b(240, 320, CV_32FC1);
  rng.fill(a, cv::RNG::UNIFORM, 0, 255);
  rng.fill(b, cv::RNG::UNIFORM, 0, 255);
  NodeParams typical{40.0, 3, 5, 4, 2}, largest{255.0, 16, 16, 16, 8};
  if (!table)
    std::printf("%-16s %12s %12s   (microseconds of CPU per call on 320x240, one thread)\n", "function", "typical",
                "largest");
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
    if (table) {
      std::printf("    {\"%s\", %.0f, %.0f},\n", r.name.c_str(), r.typical, r.largest);
      continue;
    }
    std::printf("%-16s %12.1f %12.1f\n", r.name.c_str(), r.typical, r.largest);
    sum += r.typical;
  }
  if (!table) std::printf("mean over functions (typical genes): %.1f us\n", sum / static_cast<double>(rows.size()));
  return 0;
}
