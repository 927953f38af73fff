#include "cgpip/codegen/frame_timing.hpp"

#include <algorithm>
#include <chrono>
#include <functional>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "cgpip/datasets/planes.hpp"
#include "cgpip/genome/endpoint.hpp"
#include "cgpip/genome/interpreter.hpp"

namespace cgpip::codegen {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Restores OpenCV's thread count when the measurement ends.
class SingleThread {
 public:
  SingleThread() : previous_(cv::getNumThreads()) { cv::setNumThreads(1); }
  ~SingleThread() { cv::setNumThreads(previous_); }
  SingleThread(const SingleThread&) = delete;
  SingleThread& operator=(const SingleThread&) = delete;

 private:
  int previous_;
};

// run(k, planes_ms, program_ms) runs program k once and reports its two parts.
std::vector<FrameTiming> measure(std::size_t count, cv::Size size, double budget_seconds,
                                 const std::function<void(std::size_t, double&, double&)>& run) {
  const SingleThread one;
  std::vector<std::vector<double>> planes(count), program(count);
  double a = 0, b = 0;
  for (std::size_t k = 0; k < count; ++k) run(k, a, b);  // warm-up: first-touch allocations, lazy tables
  const auto start = Clock::now();
  for (int round = 0; round < 1000; ++round) {
    if (round >= 3 && std::chrono::duration<double>(Clock::now() - start).count() >= budget_seconds) break;
    for (std::size_t k = 0; k < count; ++k) {
      run(k, a, b);
      planes[k].push_back(a);
      program[k].push_back(b);
    }
  }
  std::vector<FrameTiming> out(count);
  for (std::size_t k = 0; k < count; ++k) {
    out[k].size = size;
    out[k].planes_ms = median(planes[k]);
    out[k].program_ms = median(program[k]);
    out[k].runs = static_cast<int>(program[k].size());
  }
  return out;
}

// The endpoint is part of the filter's cost, and not a small one: an adaptive threshold box-filters the whole image
// (for Type A filters saturate8 costs about what the global threshold does).
void run_program_and_threshold(const Phenotype& p, const std::vector<cv::Mat>& planes) {
  const cv::Mat mask = endpoint_mask(run_program(p, planes), p.endpoint, p.threshold, false);
}

}  // namespace

std::vector<FrameTiming> time_per_frame(const std::vector<const Phenotype*>& programs, const cv::Mat& frame,
                                        cv::Size size, double budget_seconds) {
  cv::Mat resized;
  cv::resize(frame, resized, size, 0, 0, cv::INTER_AREA);
  return measure(programs.size(), size, budget_seconds, [&](std::size_t k, double& planes_ms, double& program_ms) {
    auto t0 = Clock::now();
    const std::vector<cv::Mat> planes = frame_to_planes(resized);
    planes_ms = ms_since(t0);
    t0 = Clock::now();
    run_program_and_threshold(*programs[k], planes);
    program_ms = ms_since(t0);
  });
}

std::vector<FrameTiming> time_per_frame_on_planes(const std::vector<const Phenotype*>& programs,
                                                  const std::vector<cv::Mat>& planes, cv::Size size,
                                                  double budget_seconds) {
  std::vector<cv::Mat> resized(planes.size());
  for (std::size_t k = 0; k < planes.size(); ++k) cv::resize(planes[k], resized[k], size, 0, 0, cv::INTER_AREA);
  return measure(programs.size(), size, budget_seconds, [&](std::size_t k, double& planes_ms, double& program_ms) {
    planes_ms = 0;
    const auto t0 = Clock::now();
    run_program_and_threshold(*programs[k], resized);
    program_ms = ms_since(t0);
  });
}

}  // namespace cgpip::codegen
