#pragma once
// Running the compiler and pkg-config without a shell, so that no path needs quoting and nothing the user's folder
// names contain is ever interpreted.

#include <string>
#include <vector>

namespace cgpip::deploy::detail {

struct ProcessResult {
  bool started = false;  // false when the program could not be run at all (not installed, not on PATH)
  int exit_code = -1;    // -1 when it was killed by a signal
  std::string output;    // stdout and stderr together, or why it could not start
};

// argv[0] is looked up on PATH; stdin is /dev/null.
ProcessResult run_process(const std::vector<std::string>& argv);

// The words of a command string, split at whitespace (for $CXX and pkg-config's output, which hold no quoting).
std::vector<std::string> split_words(const std::string& text);

// argv as one line a POSIX shell reads back as the same words, for messages.
std::string shell_line(const std::vector<std::string>& argv);

}  // namespace cgpip::deploy::detail
