#pragma once
// Runs a decoded program on one frame's planes, without any cache: the reference the cached evaluator
// and generated code are compared against.

#include <vector>

#include <opencv2/core/mat.hpp>

#include "cgpip/genome/phenotype.hpp"

namespace cgpip {

// One image per operation of the phenotype, in its order.
std::vector<cv::Mat> run_operations(const Phenotype& program, const std::vector<cv::Mat>& planes);

// The program's output before thresholding (CV_32FC1).
cv::Mat run_program(const Phenotype& program, const std::vector<cv::Mat>& planes);

// Computes one operation given its input images (in the operation's input order).
cv::Mat compute_operation(const Operation& op, const cv::Mat& in0, const cv::Mat& in1);

// Planes must all be CV_32FC1 of one size, as many as the program was evolved for.
void check_planes(const std::vector<cv::Mat>& planes, int input_count);

}  // namespace cgpip
