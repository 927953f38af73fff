#pragma once
// The one table of CGP-IP functions (appendix A). Interpreter, mutation, the genome JSON format and the
// code generator all read this table; adding a function means adding one entry to function_set.cpp
// (and its implementation to ops.hpp).

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include <opencv2/core/mat.hpp>

#include "cgpip/functions/node_params.hpp"

namespace cgpip {

// Which parameter genes a function reads. Genes a function does not read are left out of its
// phenotype identity and its cache key, so mutating them is neutral.
enum GeneBits : std::uint8_t {
  kGeneNone = 0,
  kGeneP0 = 1u << 0,
  kGeneP1 = 1u << 1,
  kGeneP2 = 1u << 2,
  kGeneFrequency = 1u << 3,
  kGeneOrientation = 1u << 4,
};

// The input-pointer functions INP, INPP and SKIP do no image work: decoding resolves them to an input
// plane (see genome/phenotype.hpp). NOP is resolved to its first input the same way.
enum class InputMove : std::uint8_t { none, next, previous, skip };

// Computes one node. in0/in1 are CV_32FC1 images of the frame size. A function of arity 1 ignores in1;
// a function of arity 0 uses in0 only for its size. The result is a new CV_32FC1 image of that size
// whose pixels are all finite.
using FunctionImpl = cv::Mat (*)(const cv::Mat& in0, const cv::Mat& in1, const NodeParams& p);

struct FunctionInfo {
  std::string_view name;           // stable identifier, stored in genome files
  int arity = 1;                   // 0, 1 or 2 image inputs
  std::uint8_t genes = kGeneNone;  // GeneBits read by impl
  InputMove input_move = InputMove::none;
  bool is_nop = false;          // pass-through of the first input
  FunctionImpl impl = nullptr;  // null for NOP and the input-pointer functions
  // C++ call for generated code: "{0}" and "{1}" are the input expressions, "{p0}", "{p1}", "{p2}",
  // "{f}" and "{o}" the gene values. Calls name functions of cgpip::ops (ops.hpp).
  std::string_view call;
  std::string_view doc;  // one line: what it computes and how it sanitises its genes
  // The genes as impl effectively uses them (e.g. P1 = -4 and 5 both give a 5-pixel kernel):
  // impl(canonical(p)) == impl(p), bit for bit except for Gabor orientations O and O ± 8, whose kernels
  // agree up to float rounding. Decoding stores these, so genomes that differ only in such genes have
  // the same phenotype and share cache entries, and every path (interpreter, evaluator, generated code)
  // computes with the canonical genes. Null: the genes are used as they are.
  NodeParams (*canonical)(const NodeParams&) = nullptr;
};

std::span<const FunctionInfo> function_set();
const FunctionInfo& function_info(int index);
// Index of the function with this name, or nullopt.
std::optional<int> find_function(std::string_view name);

}  // namespace cgpip
