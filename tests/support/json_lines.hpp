#pragma once
// Logs written one JSON object per line (the simulator's and the bridge's), read back whole.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cgpip::test {

// Every non-empty line parsed; a line that is not JSON throws, so a corrupt log fails the test.
inline std::vector<nlohmann::json> read_json_lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<nlohmann::json> out;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

}  // namespace cgpip::test
