#include "http_options.hpp"

#include <fstream>
#include <stdexcept>

#include "commands.hpp"

namespace cgpip {

namespace {

// The token's first line, without surrounding blanks; a file that holds none is an error, not an open door.
std::string read_token(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw UsageError("--http-token-file " + file + ": cannot read it");
  std::string line;
  std::getline(in, line);
  const auto first = line.find_first_not_of(" \t\r"), last = line.find_last_not_of(" \t\r");
  if (first == std::string::npos) throw UsageError("--http-token-file " + file + ": the first line is empty");
  return line.substr(first, last - first + 1);
}

}  // namespace

void add_http_options(CLI::App& cmd, HttpArgs& args) {
  cmd.add_option("--http", args.address,
                 "Serve the dashboard and /metrics at HOST:PORT (e.g. 127.0.0.1:8080; port 0: any free one)");
  cmd.add_option("--http-token-file", args.token_file,
                 "File whose first line is the token that cancelling from the dashboard needs")
      ->check(CLI::ExistingFile);
  cmd.add_option("--http-cache", args.cache, "Folder for the pictures and exports the dashboard draws");
}

std::optional<dashboard::DashboardOptions> dashboard_options(const HttpArgs& args,
                                                             const std::filesystem::path& default_cache,
                                                             std::function<void(const std::string&)> log) {
  if (args.address.empty()) return std::nullopt;
  dashboard::DashboardOptions o;
  try {
    dashboard::parse_listen_address(args.address, o.host, o.port);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--http: ") + e.what());
  }
  if (!args.token_file.empty()) o.token = read_token(args.token_file);
  o.cache_dir = args.cache.empty() ? default_cache : std::filesystem::path(args.cache);
  o.log = std::move(log);
  return o;
}

}  // namespace cgpip
