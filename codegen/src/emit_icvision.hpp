#pragma once

#include "cgpip/codegen/emit_cpp.hpp"
#include "program_listing.hpp"

namespace cgpip::codegen {

// The header and source of an icVision filter module (without the runtime headers); the source includes the runtime
// headers with `runtime_includes`.
std::vector<GeneratedFile> icvision_files(const FilterShape& shape, const std::string& preamble,
                                          const std::string& runtime_includes);

}  // namespace cgpip::codegen
