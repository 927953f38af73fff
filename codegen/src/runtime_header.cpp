#include "cgpip/codegen/runtime_header.hpp"

namespace cgpip {

namespace codegen::detail {
extern const char kOpsRuntimeText[];
}

std::string_view runtime_header_text() { return codegen::detail::kOpsRuntimeText; }

}  // namespace cgpip
