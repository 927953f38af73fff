#pragma once

#include "cgpip/codegen/emit_cpp.hpp"
#include "program_listing.hpp"

namespace cgpip::codegen {

// The files that make the filter a YARP RFModule, beside the plain class: <Name>FilterModule.hpp (the module),
// main.cpp and CMakeLists.txt (built against an installed YARP).
std::vector<GeneratedFile> rfmodule_files(const FilterShape& shape, const std::string& preamble);

}  // namespace cgpip::codegen
