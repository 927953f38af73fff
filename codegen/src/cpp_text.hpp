#pragma once
// Small text helpers for generated C++: literals that round-trip exactly, identifiers, call templates.

#include <string>
#include <string_view>
#include <vector>

#include "cgpip/functions/node_params.hpp"

namespace cgpip::codegen {

// A double literal that reads back as exactly `value`: the shortest decimal that round-trips, always with
// a '.' or an exponent so that it stays a double ("5.0", "0.1", "1e-07"). Non-finite values become
// std::numeric_limits expressions.
std::string cpp_double(double value);

// `name` as a C++ identifier in CamelCase: "weizmann_horse" -> "WeizmannHorse", "3d cups" -> "F3dCups".
std::string camel_identifier(std::string_view name);

// A function table `call` template with "{0}", "{1}" replaced by the input expressions and "{p0}",
// "{p1}", "{p2}", "{f}", "{o}" by the gene values (P0 by cpp_double, the others as ints).
std::string fill_call(std::string_view call, const std::vector<std::string>& inputs, const NodeParams& p);

// `text` with every occurrence of `token` replaced by `by`.
std::string replace_all(std::string text, std::string_view token, std::string_view by);

// Each line with `prefix` before it and a newline after it: a block of comments.
std::string comment_lines(const std::vector<std::string>& lines, std::string_view prefix = "// ");

}  // namespace cgpip::codegen
