#include "cgpip/yarp/name_server.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>

#include "cgpip/yarp/name_client.hpp"
#include "cgpip/yarp/wire.hpp"

namespace cgpip::yarp {

namespace {
constexpr const char* kEnd = "*** end of message\r\n";

// Strips the "VER " left after the 8-byte NAME_SER magic and any "NAME_SERVER " prefix.
std::string_view strip_prefixes(std::string_view line) {
  for (;;) {
    if (line.starts_with("VER ")) {
      line.remove_prefix(4);
    } else if (line.starts_with("NAME_SERVER ")) {
      line.remove_prefix(12);
    } else {
      return line;
    }
  }
}

bool port_is_free(const std::string& host, int port) {
  try {
    Listener probe = Listener::bind(host, port);
    return true;
  } catch (const NetworkError&) {
    return false;
  }
}
}  // namespace

NameServer::NameServer(Options options) : options_(std::move(options)) {
  listener_ = Listener::bind(options_.host, options_.port);
  next_port_ = options_.first_port > 0 ? options_.first_port : listener_.port() + 2;
  // yarpserver is itself the port /root (the default namespace): `yarp name list` shows it, and `yarp clean`
  // finds the server by that name.
  ports_["/root"] = Contact{"/root", options_.host, listener_.port(), "tcp"};
  thread_ = std::thread([this] { serve(); });
}

NameServer::~NameServer() { stop(); }

void NameServer::stop() {
  if (stopping_.exchange(true)) return;
  if (thread_.joinable()) thread_.join();
  {
    std::lock_guard lock(conn_mutex_);
    for (Socket* s : open_) s->shutdown();
  }
  connections_.join_all();
  listener_.close();
}

void NameServer::serve() {
  connections_.serve(listener_, stopping_, conn_mutex_, [this](Socket s) { handle(std::move(s)); });
}

void NameServer::handle(Socket s) {
  {
    std::lock_guard lock(conn_mutex_);
    open_.push_back(&s);
  }
  try {
    s.set_timeout(Millis(10000));
    const Handshake h = read_handshake(s);
    const std::string remote = s.peer_host();
    if (h.carrier == Carrier::name_ser) {
      // The rest of the first line, then any further lines until the client hangs up.
      while (auto line = s.read_line(65536)) {
        const std::string_view cmd = strip_prefixes(*line);
        if (cmd.empty()) continue;
        s.write_all(apply(cmd, remote));
      }
    } else if (h.carrier == Carrier::tcp || h.carrier == Carrier::fast_tcp) {
      // A Bottle per command, as NetworkBase::write sends one to the port /root (what `yarp clean` does).
      s.write_all(handshake_reply(h.carrier, h.sender, port()));
      VersionGuess version(YarpVersion::v3);
      for (;;) {
        Message m;
        try {
          m = read_message(s);
        } catch (const ConnectionClosed&) {
          break;
        }
        const char key = m.command.key;
        if (key == 'd' || key == 'D') {
          version.observe(m.payload);
          Bottle reply;
          try {
            reply = apply_bottle(Bottle::decode(m.payload, version.version()), remote);
          } catch (const ProtocolError& e) {
            reply = Bottle{"error", std::string("malformed command: ") + e.what()};
          }
          if (key == 'd') s.write_all(reply.encode(version.version()));
        }
        if (h.carrier == Carrier::tcp) s.write_all(encode_ack());
        if (key == 'q') break;
      }
    } else if (carrier_is_text(h.carrier)) {
      s.write_all(handshake_reply(h.carrier, h.sender, port()));
      while (auto line = s.read_line(65536)) {
        std::string cmd = *line;
        if (cmd == "d" || cmd == "D") {
          auto next = s.read_line(65536);
          if (!next) break;
          cmd = *next;
        }
        if (cmd == "q") break;
        s.write_all(apply(strip_prefixes(cmd), remote));
        if (h.carrier == Carrier::text_ack) s.write_all("<ACK>\r\n");
      }
    }
  } catch (const std::exception&) {
    // A broken client only loses its own connection.
  }
  std::lock_guard lock(conn_mutex_);
  open_.erase(std::remove(open_.begin(), open_.end(), &s), open_.end());
}

Bottle NameServer::apply_bottle(const Bottle& command, const std::string& remote_host) {
  std::vector<std::string> words;
  for (const Value& v : command) words.push_back(v.is_string() ? v.as_string() : v.to_text());
  // NameServiceOnTriples: "bot" asks for the reply as a Bottle (a port as (name ..) (ip ..) (port_number ..)
  // (carrier ..)); without it the reply is the legacy text, here one string per line.
  if (!words.empty() && words[0] == "bot") {
    words.erase(words.begin());
    const auto entry = [](const Contact& c) {
      return Bottle{"port", Bottle{"name", c.name}, Bottle{"ip", c.host}, Bottle{"port_number", c.port},
                    Bottle{"carrier", c.carrier}};
    };
    if (!words.empty() && words[0] == "list") {
      std::lock_guard lock(mutex_);
      Bottle reply{"ports"};
      for (const auto& [name, c] : ports_)
        if (words.size() < 2 || name.rfind(words[1], 0) == 0) reply.add(entry(c));
      return reply;
    }
    if (words.size() >= 2 && words[0] == "query") {
      if (const auto c = lookup(words[1])) return entry(*c);
      return Bottle{"port", Bottle{"error", -2, "port not known"}};
    }
  }
  if (!words.empty() && words[0] == "gc") return Bottle{"garbage collection done."};
  std::string line;
  for (const auto& w : words) line += (line.empty() ? "" : " ") + w;
  Bottle reply;
  const std::string all = apply(line, remote_host);
  std::string_view text = all;
  while (!text.empty()) {
    const auto eol = text.find("\r\n");
    const std::string_view one = text.substr(0, eol);
    if (one != "*** end of message") reply.add(std::string(one));
    if (eol == std::string_view::npos) break;
    text.remove_prefix(eol + 2);
  }
  return reply;
}

std::string NameServer::registration_line(const Contact& c) {
  return "registration name " + c.name + " ip " + c.host + " port " + std::to_string(c.port) + " type " + c.carrier +
         "\r\n";
}

int NameServer::allocate_port_locked(const std::string& host) {
  for (int tries = 0; tries < 1000; ++tries) {
    const int p = next_port_++;
    if (next_port_ > 65535) next_port_ = 10002;
    const bool taken = std::any_of(ports_.begin(), ports_.end(),
                                   [&](const auto& kv) { return kv.second.port == p && kv.second.host == host; });
    if (!taken && port_is_free(options_.host, p)) return p;
  }
  throw NetworkError("name server: no free port to allocate");
}

std::optional<Contact> NameServer::lookup(const std::string& name) const {
  std::lock_guard lock(mutex_);
  auto it = ports_.find(name);
  if (it == ports_.end()) return std::nullopt;
  return it->second;
}

std::string NameServer::apply(std::string_view command, const std::string& remote_host) {
  const auto w = split_words(command);
  if (w.empty()) return kEnd;
  std::lock_guard lock(mutex_);
  const std::string& op = w[0];
  if (op == "register" && w.size() >= 2) {
    Contact c;
    c.name = w[1];
    if (c.name == "...") c.name = "/tmp/port/" + std::to_string(ports_.size() + 1);
    c.carrier = w.size() > 2 && w[2] != "..." ? w[2] : "tcp";
    c.host = w.size() > 3 && w[3] != "..." ? w[3] : remote_host;
    int port = 0;
    if (w.size() > 4 && w[4] != "...") std::from_chars(w[4].data(), w[4].data() + w[4].size(), port);
    // A peer may not fill the table: a new name beyond the bound is refused, as an unknown one is queried.
    if (!ports_.count(c.name) && ports_.size() >= kMaxRegistrations) return kEnd;
    c.port = port > 0 && port <= 65535 ? port : allocate_port_locked(c.host);
    ports_[c.name] = c;  // an existing registration is silently replaced
    properties_.erase(c.name);
    return registration_line(c) + kEnd;
  }
  if (op == "query" && w.size() >= 2) {
    auto it = ports_.find(w[1]);
    return it == ports_.end() ? std::string(kEnd) : registration_line(it->second) + kEnd;
  }
  if (op == "unregister" && w.size() >= 2) {
    ports_.erase(w[1]);
    properties_.erase(w[1]);
    return kEnd;
  }
  if ((op == "set" || op == "get") && w.size() >= 3) {
    if (!ports_.count(w[1])) return kEnd;  // properties only of registered ports, so they are bounded with them
    if (op == "set" && (w.size() - 3 > kMaxPropertyValues ||
                        (!properties_[w[1]].count(w[2]) && properties_[w[1]].size() >= kMaxPropertiesPerPort)))
      return kEnd;
    auto& values = properties_[w[1]][w[2]];
    if (op == "set") values = std::set<std::string>(w.begin() + 3, w.end());
    std::string line = "port " + w[1] + " property " + w[2] + " =";
    for (const auto& v : values) line += " " + v;  // the real server answers with the sorted set
    return line + "\r\n" + kEnd;
  }
  if (op == "announce") return "[ok]\r\n";
  if (op == "gc") return std::string("garbage collection done.\r\n") + kEnd;  // nothing to collect here
  if (op == "list") {
    std::string out;
    for (const auto& [name, c] : ports_) out += registration_line(c);
    return out + kEnd;
  }
  return kEnd;
}

}  // namespace cgpip::yarp
