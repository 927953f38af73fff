#pragma once
// What one call of a function costs, estimated from a table measured by `bench_functions --table` (CPU time of
// one thread on a 320x240 image, with typical and with the largest neighbourhood genes). The time objective
// (--objectives quality,time) ranks programs by these estimates, because a clock read during evolution would make
// the same seed give different runs; the front it finds is timed for real afterwards.

#include "cgpip/functions/node_params.hpp"

namespace cgpip {

// Microseconds of one call of function_info(function) on a 320x240 image: the typical-gene cost, rising linearly
// with the kernel size genes (P1, P2) up to the largest-gene cost at 16 (never falling: a
// measured largest below the typical is noise). 0 for the functions that do no image work.
double estimated_call_us(int function, const NodeParams& p);
// Whether the table holds the function (a function added since costs the mean of the others until it is measured).
bool has_measured_cost(int function);

}  // namespace cgpip
