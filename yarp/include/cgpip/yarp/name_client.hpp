#pragma once
// Client of the YARP name server (ROBOT-INTERFACES.md 1a), over its legacy text protocol: one TCP connection per
// command, "NAME_SERVER <cmd>\n", and reply lines up to one starting with '*' ("*** end of message")
// or '[' ("[ok]", which `announce` gets with no end line) or EOF (NameClient.cpp `send`).
// The server is found from yarp.conf in $YARP_CONFIG_HOME, else $XDG_CONFIG_HOME/yarp, else
// ~/.config/yarp; the file is `IP PORT [mode]` or a Property with a [name] group holding host and port.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cgpip/yarp/socket.hpp"

namespace cgpip::yarp {

// Where a port can be reached.
struct Contact {
  std::string name;
  std::string host;
  int port = 0;
  std::string carrier = "tcp";
  friend bool operator==(const Contact&, const Contact&) = default;
};

struct NameServerAddress {
  std::string host;
  int port = 10000;
  std::string mode = "yarp";
  friend bool operator==(const NameServerAddress&, const NameServerAddress&) = default;
};

inline constexpr int kDefaultNameServerPort = 10000;

// The whitespace-separated words of a name-server line (both sides of the text protocol).
std::vector<std::string> split_words(std::string_view line);

std::filesystem::path yarp_config_home();  // the directory, by the lookup order above
// yarp.conf, or "<namespace with non-alphanumerics as _>.conf" for a non-default $YARP_NAMESPACE.
std::filesystem::path yarp_conf_path();
std::optional<NameServerAddress> parse_yarp_conf(std::string_view text);
std::optional<NameServerAddress> read_yarp_conf(const std::filesystem::path& file);

class NameClient {
 public:
  NameClient(std::string host, int port, Millis timeout = Millis(5000));
  explicit NameClient(const NameServerAddress& a, Millis timeout = Millis(5000));
  // From yarp.conf; a NetworkError naming the file when there is none or it cannot be read.
  static NameClient from_config(Millis timeout = Millis(5000));

  const std::string& host() const { return host_; }
  int port() const { return port_; }

  // The exact bytes of one command. YARP itself ends string commands (query, unregister, announce)
  // with "\n" and Bottle-built ones (register, set) with "\r\n"; both are accepted by the server.
  static std::string encode_command(std::string_view command, std::string_view eol = "\n");
  // Sends one command, returns the reply lines (without line endings, the end line included).
  std::vector<std::string> send(std::string_view command, std::string_view eol = "\n");

  std::optional<Contact> query(const std::string& name);
  // `register NAME CARRIER HOST PORT`; "..." lets the server choose, nullopt port -> "...".
  // The real library sends `register /name ... <ip> -1` when opening a port.
  Contact register_port(const std::string& name, const std::string& carrier = "tcp", const std::string& host = "...",
                        std::optional<int> port = std::nullopt);
  void unregister(const std::string& name);
  // `set NAME PROP V...`; the reply line `port NAME property PROP = V...` as a list of values.
  std::vector<std::string> set(const std::string& name, const std::string& property,
                               const std::vector<std::string>& values);
  bool announce(const std::string& name);

  static std::string register_command(const std::string& name, const std::string& carrier, const std::string& host,
                                      std::optional<int> port);
  // `registration name N ip H port P type C` -> Contact; nullopt for anything else.
  static std::optional<Contact> parse_registration(std::string_view line);

 private:
  std::string host_;
  int port_;
  Millis timeout_;
};

}  // namespace cgpip::yarp
