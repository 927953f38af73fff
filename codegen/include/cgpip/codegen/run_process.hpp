#pragma once
// Running an external program (Graphviz dot, the compiler) without a shell, so that no path needs quoting
// and nothing a folder name contains is ever interpreted.

#include <string>
#include <vector>

namespace cgpip::codegen {

struct ProcessResult {
  bool started = false;  // false when the program could not be run at all (e.g. not installed)
  int exit_code = -1;
  std::string output;  // stdout and stderr together, or why it could not start
};

// argv[0] is looked up on PATH.
ProcessResult run_process(const std::vector<std::string>& argv);

}  // namespace cgpip::codegen
