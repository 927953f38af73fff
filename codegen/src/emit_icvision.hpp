#pragma once

#include "cgpip/codegen/emit_cpp.hpp"
#include "program_listing.hpp"

namespace cgpip::codegen {

// The header and source of an icVision filter module (without the runtime header).
std::vector<GeneratedFile> icvision_files(const FilterShape& shape, const std::string& preamble);

}  // namespace cgpip::codegen
