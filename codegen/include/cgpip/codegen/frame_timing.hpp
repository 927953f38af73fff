#pragma once
// Time per frame of programs, measured in this process: the planes of the frame, the program's operations
// and the endpoint that makes the mask. The operations are the cgpip::ops calls that the generated code makes, in
// the same order, so this is the exported filter's cost (bench_export measures the compiled generated code itself).
// Measured on one core (OpenCV's thread pool is set to 1 thread meanwhile), as the thesis quotes its filters.

#include <vector>

#include <opencv2/core/mat.hpp>

#include "cgpip/genome/phenotype.hpp"

namespace cgpip::codegen {

struct FrameTiming {
  cv::Size size;
  double planes_ms = 0;   // frame -> the 7 planes (frame_to_planes); 0 when timed on planes
  double program_ms = 0;  // the operations and the endpoint
  double total_ms() const { return planes_ms + program_ms; }
  int runs = 0;
};

// One timing per program, medians over runs that alternate between the programs (so that none of them
// gets a warmer cache or a quieter machine), for about `budget_seconds` in all but at least 3 runs each.
// `frame` (BGR) is resized to `size` and converted to planes in every run.
std::vector<FrameTiming> time_per_frame(const std::vector<const Phenotype*>& programs, const cv::Mat& frame,
                                        cv::Size size, double budget_seconds = 0.4);
// The same on planes built once (each resized to `size`), for programs of other inputs than a colour frame.
std::vector<FrameTiming> time_per_frame_on_planes(const std::vector<const Phenotype*>& programs,
                                                  const std::vector<cv::Mat>& planes, cv::Size size,
                                                  double budget_seconds = 0.4);

}  // namespace cgpip::codegen
