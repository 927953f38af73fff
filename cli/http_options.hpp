#pragma once
// --http, --http-token-file and --http-cache: where `cgpip server` and `cgpip train` serve their dashboard.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "cgpip/dashboard/dashboard.hpp"

namespace cgpip {

struct HttpArgs {
  std::string address;  // HOST:PORT; empty: no dashboard
  std::string token_file;
  std::string cache;
};

void add_http_options(CLI::App& cmd, HttpArgs& args);

// The dashboard's options from the arguments, or nullopt without --http; throws UsageError naming a bad
// address or token file.
std::optional<dashboard::DashboardOptions> dashboard_options(const HttpArgs& args,
                                                             const std::filesystem::path& default_cache,
                                                             std::function<void(const std::string&)> log);

}  // namespace cgpip
