#include "cgpip/codegen/runtime_header.hpp"

namespace cgpip::codegen {

namespace detail {
extern const char kOpsRuntimeText[];
}

std::string_view runtime_header_text() { return detail::kOpsRuntimeText; }

}  // namespace cgpip::codegen
