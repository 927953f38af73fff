#include "cgpip/codegen/runtime_header.hpp"

namespace cgpip::codegen {

namespace detail {
extern const char kOpsRuntimeText[];
extern const char kInstancesRuntimeText[];
}  // namespace detail

std::string_view runtime_header_text() { return detail::kOpsRuntimeText; }
std::string_view instances_header_text() { return detail::kInstancesRuntimeText; }

}  // namespace cgpip::codegen
