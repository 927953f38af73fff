#pragma once
// The runtime of generated filters: the text of functions/include/cgpip/functions/ops.hpp, embedded into
// the library at build time (codegen/cmake/embed_text.cmake), so that `cgpip export` writes the very
// implementation the interpreter runs, byte for byte, also from an installed binary.

#include <string_view>

namespace cgpip::codegen {

inline constexpr std::string_view kRuntimeHeaderName = "cgpip_ops.hpp";

std::string_view runtime_header_text();

}  // namespace cgpip::codegen
