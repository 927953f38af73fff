#pragma once
// The estimated time of a program's operations on one frame, for the time objective. It sums the measured cost
// of each call (functions/function_costs.hpp), scaled by the frame's pixels, so it is the same on every machine
// and every run: a clock read during evolution would make the same seed give different runs.

#include <opencv2/core/types.hpp>

#include "cgpip/genome/phenotype.hpp"

namespace cgpip {

// Milliseconds of the operations on a frame of `size`. The planes and the endpoint cost every program about
// the same and are left out; codegen/frame_timing.hpp measures the whole filter.
double estimated_program_ms(const Phenotype& program, cv::Size size = {320, 240});

}  // namespace cgpip
