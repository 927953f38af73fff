#include "yarp_options.hpp"

#include "commands.hpp"

namespace cgpip {

void add_yarp_options(CLI::App& cmd, YarpArgs& args, const std::string& name_server_help) {
  cmd.add_option("--yarp", args.name_server, "Name server HOST:PORT (" + name_server_help + ")");
  cmd.add_option("--yarp-version", args.version,
                 "YARP release of the peers, 3 (3.x) or 4 (4.0): the float tags of the Bottles sent, and how a "
                 "peer's are read until its own bytes tell which it speaks")
      ->capture_default_str()
      ->check(CLI::IsMember({3, 4}));
}

std::optional<cgpip::yarp::NameServerAddress> name_server_of(const YarpArgs& args) {
  if (args.name_server.empty()) return std::nullopt;
  const auto colon = args.name_server.rfind(':');
  const auto bad = [&] { return UsageError("--yarp: '" + args.name_server + "' is not HOST:PORT"); };
  if (colon == std::string::npos || colon == 0) throw bad();
  int port = 0;
  try {
    std::size_t used = 0;
    port = std::stoi(args.name_server.substr(colon + 1), &used);
    if (used != args.name_server.size() - colon - 1) throw bad();
  } catch (const std::logic_error&) {
    throw bad();
  }
  if (port <= 0 || port > 65535) throw bad();
  return cgpip::yarp::NameServerAddress{args.name_server.substr(0, colon), port, "yarp"};
}

cgpip::yarp::YarpVersion version_of(const YarpArgs& args) {
  return args.version == 4 ? cgpip::yarp::YarpVersion::v4 : cgpip::yarp::YarpVersion::v3;
}

}  // namespace cgpip
