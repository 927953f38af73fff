#pragma once
// --yarp HOST:PORT and --yarp-version: which YARP name server `cgpip bridge` and `cgpip sim` use, and which
// YARP release family (3.x or 4.0, whose Bottle float tags differ) their peers speak.

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "cgpip/yarp/bottle.hpp"
#include "cgpip/yarp/name_client.hpp"

namespace cgpip {

struct YarpArgs {
  std::string name_server;  // HOST:PORT; empty: the command's default
  int version = 3;
};

// `name_server_help` says what happens without --yarp.
void add_yarp_options(CLI::App& cmd, YarpArgs& args, const std::string& name_server_help);

// The name server of --yarp, nullopt without it; UsageError for what is not HOST:PORT.
std::optional<cgpip::yarp::NameServerAddress> name_server_of(const YarpArgs& args);
cgpip::yarp::YarpVersion version_of(const YarpArgs& args);

}  // namespace cgpip
