#include "cgpip/genome/program_cost.hpp"

#include "cgpip/functions/function_costs.hpp"

namespace cgpip {

double estimated_program_ms(const Phenotype& program, cv::Size size) {
  double us = 0;
  for (const Operation& op : program.ops) us += estimated_call_us(op.function, op.params);
  // The table is per 320x240 frame; the functions are linear in the pixels.
  return us / 1000.0 * static_cast<double>(size.area()) / (320.0 * 240.0);
}

}  // namespace cgpip
