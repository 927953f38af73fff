#include "cgpip/yarp/name_client.hpp"

#include <cctype>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace cgpip::yarp {

std::vector<std::string> split_words(std::string_view s) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    const std::size_t start = i;
    while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i > start) out.emplace_back(s.substr(start, i - start));
  }
  return out;
}

namespace {

std::optional<int> to_port(const std::string& s) {
  int v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || v <= 0 || v > 65535) return std::nullopt;
  return v;
}

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}
}  // namespace

std::filesystem::path yarp_config_home() {
  if (auto v = env("YARP_CONFIG_HOME"); !v.empty()) return v;
  if (auto v = env("XDG_CONFIG_HOME"); !v.empty()) return std::filesystem::path(v) / "yarp";
  return std::filesystem::path(env("HOME")) / ".config" / "yarp";
}

std::filesystem::path yarp_conf_path() {
  const std::string ns = env("YARP_NAMESPACE");
  if (ns.empty() || ns == "/root") return yarp_config_home() / "yarp.conf";
  std::string file;
  for (char c : ns) file += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return yarp_config_home() / (file + ".conf");
}

std::optional<NameServerAddress> parse_yarp_conf(std::string_view text) {
  std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return std::nullopt;
  if (text[first] == '[') {
    // Property form: host/port keys inside the [name] group.
    NameServerAddress a;
    bool in_name = false, have_host = false;
    std::istringstream in{std::string(text)};
    std::string line;
    while (std::getline(in, line)) {
      const auto w = split_words(line);
      if (w.empty()) continue;
      if (w[0].front() == '[') {
        in_name = w[0] == "[name]";
        continue;
      }
      if (!in_name || w.size() < 2) continue;
      if (w[0] == "host") {
        a.host = w[1];
        have_host = true;
      } else if (w[0] == "port") {
        auto p = to_port(w[1]);
        if (!p) return std::nullopt;
        a.port = *p;
      } else if (w[0] == "mode") {
        a.mode = w[1];
      }
    }
    if (!have_host) return std::nullopt;
    return a;
  }
  const auto w = split_words(text);
  if (w.size() < 2) return std::nullopt;
  auto p = to_port(w[1]);
  if (!p) return std::nullopt;
  NameServerAddress a{w[0], *p, w.size() > 2 ? w[2] : "yarp"};
  return a;
}

std::optional<NameServerAddress> read_yarp_conf(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_yarp_conf(ss.str());
}

NameClient::NameClient(std::string host, int port, Millis timeout)
    : host_(std::move(host)), port_(port), timeout_(timeout) {}
NameClient::NameClient(const NameServerAddress& a, Millis timeout) : NameClient(a.host, a.port, timeout) {}

NameClient NameClient::from_config(Millis timeout) {
  const auto path = yarp_conf_path();
  const auto a = read_yarp_conf(path);
  if (!a) throw NetworkError("no YARP name server address in " + path.string() + " (expected `IP PORT [mode]`)");
  return NameClient(*a, timeout);
}

std::string NameClient::encode_command(std::string_view command, std::string_view eol) {
  return "NAME_SERVER " + std::string(command) + std::string(eol);
}

std::vector<std::string> NameClient::send(std::string_view command, std::string_view eol) {
  Socket s = Socket::connect(host_, port_, timeout_);
  s.write_all(encode_command(command, eol));
  std::vector<std::string> lines;
  for (;;) {
    auto line = s.read_line(65536);
    if (!line) break;  // the server may close instead of sending an end line
    lines.push_back(*line);
    if (line->size() > 1 && ((*line)[0] == '*' || (*line)[0] == '[')) break;
  }
  return lines;
}

std::optional<Contact> NameClient::parse_registration(std::string_view line) {
  const auto w = split_words(line);
  if (w.size() < 9 || w[0] != "registration" || w[1] != "name" || w[3] != "ip" || w[5] != "port" || w[7] != "type")
    return std::nullopt;
  auto p = to_port(w[6]);
  if (!p) return std::nullopt;
  return Contact{w[2], w[4], *p, w[8]};
}

std::optional<Contact> NameClient::query(const std::string& name) {
  for (const auto& line : send("query " + name))
    if (auto c = parse_registration(line)) return c;
  return std::nullopt;
}

std::string NameClient::register_command(const std::string& name, const std::string& carrier, const std::string& host,
                                         std::optional<int> port) {
  return "register " + name + " " + (carrier.empty() ? "..." : carrier) + " " + (host.empty() ? "..." : host) + " " +
         (port ? std::to_string(*port) : "...");
}

Contact NameClient::register_port(const std::string& name, const std::string& carrier, const std::string& host,
                                  std::optional<int> port) {
  const auto lines = send(register_command(name, carrier, host, port), "\r\n");
  for (const auto& line : lines)
    if (auto c = parse_registration(line)) return *c;
  throw NetworkError("name server " + host_ + ":" + std::to_string(port_) + " did not register " + name +
                     (lines.empty() ? std::string(" (no reply)") : " (replied \"" + lines.front() + "\")"));
}

void NameClient::unregister(const std::string& name) { send("unregister " + name); }

std::vector<std::string> NameClient::set(const std::string& name, const std::string& property,
                                         const std::vector<std::string>& values) {
  std::string cmd = "set " + name + " " + property;
  for (const auto& v : values) cmd += " " + v;
  for (const auto& line : send(cmd, "\r\n")) {
    const auto w = split_words(line);
    if (w.size() >= 5 && w[0] == "port" && w[2] == "property" && w[4] == "=") return {w.begin() + 5, w.end()};
  }
  return {};
}

bool NameClient::announce(const std::string& name) {
  const auto lines = send("announce " + name);
  return !lines.empty() && lines.front() == "[ok]";
}

}  // namespace cgpip::yarp
