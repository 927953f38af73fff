#pragma once
// The runtime of generated filters: the text of functions/include/cgpip/functions/ops.hpp, embedded into
// the library at build time (codegen/cmake/embed_text.cmake), so that `cgpip export` writes the very
// implementation the interpreter runs, byte for byte, also from an installed binary. Likewise the instance
// labelling, instances/include/cgpip/instances/instances_runtime.hpp, for filters exported with --instances.

#include <string_view>

namespace cgpip::codegen {

inline constexpr std::string_view kRuntimeHeaderName = "cgpip_ops.hpp";
inline constexpr std::string_view kInstancesHeaderName = "cgpip_instances.hpp";

std::string_view runtime_header_text();
std::string_view instances_header_text();

}  // namespace cgpip::codegen
