#pragma once
// Runs the real cgpip binary and captures what it prints.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/temp_dir.hpp"

#include <sys/wait.h>
#include <unistd.h>

namespace cgpip::test {

struct CommandResult {
  int status = -1;
  std::string output;  // stdout and stderr together
};

inline std::string cgpip_binary() { return std::string(CGPIP_BINARY_DIR) + "/cli/cgpip"; }

inline CommandResult run_cgpip(const std::string& args) {
  const auto log = std::filesystem::temp_directory_path() / ("cgpip_cli_" + std::to_string(::getpid()) + ".log");
  const std::string command = cgpip_binary() + " " + args + " > '" + log.string() + "' 2>&1";
  CommandResult r;
  const int raw = std::system(command.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  r.output = s.str();
  std::filesystem::remove(log);
  return r;
}

inline std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}


}  // namespace cgpip::test
