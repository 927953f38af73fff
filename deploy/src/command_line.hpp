#pragma once
// Command lines for the compiler and pkg-config, which run without a shell (codegen/run_process.hpp).

#include <string>
#include <vector>

#include "cgpip/codegen/run_process.hpp"

namespace cgpip::deploy::detail {

using codegen::ProcessResult;
using codegen::run_process;

// The words of a command string, split at whitespace (for $CXX and pkg-config's output, which hold no quoting).
std::vector<std::string> split_words(const std::string& text);

// argv as one line a POSIX shell reads back as the same words, for messages.
std::string shell_line(const std::vector<std::string>& argv);

}  // namespace cgpip::deploy::detail
