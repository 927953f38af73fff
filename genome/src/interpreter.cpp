#include "cgpip/genome/interpreter.hpp"

#include <stdexcept>
#include <string>

#include "cgpip/functions/function_set.hpp"

namespace cgpip {

void check_planes(const std::vector<cv::Mat>& planes, int input_count) {
  if (static_cast<int>(planes.size()) != input_count)
    throw std::invalid_argument("the program reads " + std::to_string(input_count) + " input planes, got " +
                                std::to_string(planes.size()));
  for (std::size_t i = 0; i < planes.size(); ++i) {
    if (planes[i].type() != CV_32FC1 || planes[i].size() != planes[0].size() || planes[i].empty())
      throw std::invalid_argument("input plane " + std::to_string(i) +
                                  " is not a non-empty CV_32FC1 image of the frame size");
  }
}

cv::Mat compute_operation(const Operation& op, const cv::Mat& in0, const cv::Mat& in1) {
  return function_info(op.function).impl(in0, in1, op.params);
}

std::vector<cv::Mat> run_operations(const Phenotype& program, const std::vector<cv::Mat>& planes) {
  check_planes(planes, program.input_count);
  std::vector<cv::Mat> results;
  results.reserve(program.ops.size());
  auto image = [&](const Operand& o) -> const cv::Mat& {
    return o.kind == Operand::Kind::plane ? planes[static_cast<std::size_t>(o.index)]
                                          : results[static_cast<std::size_t>(o.index)];
  };
  for (const Operation& op : program.ops) {
    // Arity-0 functions only take the frame size from their first argument.
    const cv::Mat& in0 = op.inputs.empty() ? planes[0] : image(op.inputs[0]);
    const cv::Mat& in1 = op.inputs.size() > 1 ? image(op.inputs[1]) : in0;
    results.push_back(compute_operation(op, in0, in1));
  }
  return results;
}

cv::Mat run_program(const Phenotype& program, const std::vector<cv::Mat>& planes) {
  if (program.output.kind == Operand::Kind::plane) {
    check_planes(planes, program.input_count);
    return planes[static_cast<std::size_t>(program.output.index)].clone();
  }
  return run_operations(program, planes)[static_cast<std::size_t>(program.output.index)];
}

}  // namespace cgpip
