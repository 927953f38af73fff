#include "cgpip/yarp/wire.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace cgpip::yarp {

std::string yarp_int(std::int32_t n) {
  std::string s = "YA";
  put_int32(s, n);
  return s + "RP";
}

std::int32_t parse_yarp_int(std::string_view b, const char* what) {
  if (b.size() != 8 || b[0] != 'Y' || b[1] != 'A' || b[6] != 'R' || b[7] != 'P')
    throw ProtocolError(std::string(what) + ": expected 'YA....RP', got " + hex_preview(b));
  return get_int32(b.data() + 2);
}

std::int32_t read_yarp_int(ByteSource& in, const char* what) {
  char b[8];
  in.read(b, 8, what);
  return parse_yarp_int(std::string_view(b, 8), what);
}

namespace {
// TcpCarrier: 7777 + 3 = 0x1E64 without acks, + 128 with. The others are only recognised.
constexpr std::int32_t kTcpCode = 7777 + 3, kAck = 128;
}  // namespace

std::string carrier_magic(Carrier c) {
  switch (c) {
    case Carrier::tcp:
      return yarp_int(kTcpCode + kAck);
    case Carrier::fast_tcp:
      return yarp_int(kTcpCode);
    case Carrier::udp:
      return yarp_int(7777 + 0);
    case Carrier::mcast:
      return yarp_int(7777 + 1);
    case Carrier::shmem:
      return yarp_int(7777 + 2);
    case Carrier::text:
      return "CONNECT ";
    case Carrier::text_ack:
      return "CONNACK ";
    case Carrier::name_ser:
      return "NAME_SER";
    case Carrier::local:
      return "LOCALITY";
  }
  return {};
}

std::optional<Carrier> identify_carrier(std::string_view b) {
  if (b.size() != 8) return std::nullopt;
  if (b == "CONNECT ") return Carrier::text;
  if (b == "CONNACK ") return Carrier::text_ack;
  if (b == "NAME_SER") return Carrier::name_ser;
  if (b == "LOCALITY") return Carrier::local;
  if (b[0] != 'Y' || b[1] != 'A' || b[6] != 'R' || b[7] != 'P') return std::nullopt;
  const std::int32_t code = get_int32(b.data() + 2);
  switch (code & ~kAck) {
    case kTcpCode:
      return (code & kAck) ? Carrier::tcp : Carrier::fast_tcp;
    case 7777:
      return Carrier::udp;
    case 7778:
      return Carrier::mcast;
    case 7779:
      return Carrier::shmem;
    default:
      return std::nullopt;
  }
}

const char* carrier_name(Carrier c) {
  switch (c) {
    case Carrier::tcp:
      return "tcp";
    case Carrier::fast_tcp:
      return "fast_tcp";
    case Carrier::text:
      return "text";
    case Carrier::text_ack:
      return "text_ack";
    case Carrier::name_ser:
      return "name_ser";
    case Carrier::udp:
      return "udp";
    case Carrier::mcast:
      return "mcast";
    case Carrier::shmem:
      return "shmem";
    case Carrier::local:
      return "local";
  }
  return "?";
}

std::optional<Carrier> carrier_from_name(std::string_view n) {
  for (Carrier c : {Carrier::tcp, Carrier::fast_tcp, Carrier::text, Carrier::text_ack, Carrier::name_ser, Carrier::udp,
                    Carrier::mcast, Carrier::shmem, Carrier::local})
    if (n == carrier_name(c)) return c;
  return std::nullopt;
}

std::string encode_handshake(Carrier c, std::string_view sender) {
  std::string out = carrier_magic(c);
  if (carrier_is_text(c)) {
    out += sender;
    out += "\r\n";
  } else if (c == Carrier::tcp || c == Carrier::fast_tcp) {
    put_int32(out, static_cast<std::int32_t>(sender.size() + 1));
    out += sender;
    out += '\0';
  } else {
    throw ProtocolError(std::string("carrier ") + carrier_name(c) + " is not supported for connections");
  }
  return out;
}

std::string handshake_reply(Carrier c, std::string_view sender, std::int32_t local_port) {
  if (c == Carrier::tcp || c == Carrier::fast_tcp) return yarp_int(local_port);
  if (carrier_is_text(c)) return "Welcome " + std::string(sender) + "\r\n";
  return {};
}

std::string read_line(ByteSource& in, std::size_t max, const char* what) {
  std::string line;
  for (;;) {
    const char c = static_cast<char>(in.read_uint8(what));
    if (c == '\n') break;
    if (line.size() >= max) throw ProtocolError(std::string(what) + ": line longer than " + std::to_string(max));
    line += c;
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

Handshake read_handshake(ByteSource& in) {
  char magic[8];
  in.read(magic, 8, "carrier magic");
  const auto c = identify_carrier(std::string_view(magic, 8));
  if (!c) throw ProtocolError("unknown carrier magic " + hex_preview(std::string_view(magic, 8)));
  Handshake h{*c, {}};
  if (*c == Carrier::tcp || *c == Carrier::fast_tcp) {
    const std::int32_t len = in.read_int32("sender name length");
    if (len < 1 || len > 1024) throw ProtocolError("sender name length " + std::to_string(len) + " is absurd");
    h.sender = in.read_string(static_cast<std::size_t>(len), "sender name");
    if (h.sender.back() != '\0') throw ProtocolError("sender name is not NUL-terminated");
    h.sender.pop_back();
  } else if (carrier_is_text(*c)) {
    h.sender = read_line(in, 1024, "text sender name");
  } else if (*c != Carrier::name_ser) {
    throw ProtocolError(std::string("carrier ") + carrier_name(*c) + " is not supported");
  }
  return h;
}

std::string Stamp::text() const {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%d %.15g", seq, time);
  return buf;
}

std::optional<Stamp> Stamp::parse(std::string_view t) {
  const std::size_t sp = t.find(' ');
  if (sp == std::string_view::npos) return std::nullopt;
  Stamp s;
  auto r = std::from_chars(t.data(), t.data() + sp, s.seq);
  if (r.ec != std::errc() || r.ptr != t.data() + sp) return std::nullopt;
  std::string_view rest = t.substr(sp + 1);
  auto r2 = std::from_chars(rest.data(), rest.data() + rest.size(), s.time);
  if (r2.ec != std::errc() || r2.ptr != rest.data() + rest.size()) return std::nullopt;
  return s;
}

PortCommand PortCommand::with_text(std::string text) {
  PortCommand c;
  c.key = text.empty() ? '\0' : text[0];
  c.text = std::move(text);
  return c;
}

std::optional<std::string> PortCommand::envelope() const {
  // PortCoreInputUnit: an envelope is whatever follows "D " / "d " in a CH=0 command.
  if ((key == 'D' || key == 'd') && text.size() > 2) return text.substr(2);
  return std::nullopt;
}

std::string PortCommand::encode() const {
  std::string out;
  const bool has_text = !text.empty();
  put_int32(out, has_text ? static_cast<std::int32_t>(text.size() + 1) : 0);
  out += '~';
  out += has_text ? '\0' : key;
  out += '\0';
  out += '\1';
  if (has_text) {
    out += text;
    out += '\0';
  }
  return out;
}

PortCommand PortCommand::decode(std::string_view block, std::size_t* consumed) {
  if (block.size() < 8)
    throw ProtocolError("port command: message has " + std::to_string(block.size()) + " bytes, needs 8");
  if (block[4] != '~') throw ProtocolError("port command: byte 4 is not '~' in " + hex_preview(block.substr(0, 8)));
  PortCommand c;
  c.key = block[5];
  std::size_t used = 8;
  if (c.key == '\0') {
    // YARP reads up to the NUL and does not trust the length field; neither do we.
    const std::size_t nul = block.find('\0', 8);
    if (nul == std::string_view::npos) throw ProtocolError("port command: CH=0 string has no terminating NUL");
    c.text = std::string(block.substr(8, nul - 8));
    if (c.text.empty()) throw ProtocolError("port command: empty CH=0 string");
    c.key = c.text[0];
    used = nul + 1;
  }
  if (consumed) *consumed = used;
  return c;
}

Message Message::data(std::string payload, std::optional<std::string> envelope, bool reply) {
  Message m;
  const char key = reply ? 'd' : 'D';
  m.command = envelope ? PortCommand::with_text(std::string(1, key) + " " + *envelope) : PortCommand::simple(key);
  m.payload = std::move(payload);
  return m;
}

std::string encode_message(const Message& m) {
  const std::string cmd = m.command.encode();
  std::vector<std::size_t> blocks{cmd.size()};
  std::size_t total = 0;
  for (std::size_t b : m.block_sizes) {
    blocks.push_back(b);
    total += b;
  }
  if (m.block_sizes.empty() && !m.payload.empty()) {
    blocks.push_back(m.payload.size());
    total = m.payload.size();
  }
  if (total != m.payload.size()) throw ProtocolError("message: block sizes do not add up to the payload");
  if (m.single_block) blocks = {cmd.size() + m.payload.size()};
  if (blocks.size() > 255) throw ProtocolError("message: more than 255 blocks");
  std::string out = yarp_int(10);
  out += static_cast<char>(blocks.size());
  out += '\1';  // one reply length follows
  out.append(8, '\xFF');
  for (std::size_t b : blocks) put_int32(out, static_cast<std::int32_t>(b));
  put_int32(out, 0);
  out += cmd;
  out += m.payload;
  return out;
}

Message read_message(ByteSource& in, std::size_t max_bytes) {
  const std::int32_t header = read_yarp_int(in, "message header");
  if (header != 10) throw ProtocolError("message header: index length " + std::to_string(header) + ", expected 10");
  unsigned char index[10];
  in.read(index, 10, "message index");
  const int n_blocks = index[0], n_replies = index[1];
  if (n_blocks < 1) throw ProtocolError("message index: no blocks");
  std::vector<std::size_t> sizes;
  std::size_t total = 0;
  for (int i = 0; i < n_blocks; ++i) {
    const std::int32_t len = in.read_int32("block length");
    if (len < 0) throw ProtocolError("message index: negative block length " + std::to_string(len));
    total += static_cast<std::size_t>(len);
    if (total > max_bytes)
      throw ProtocolError("message index: " + std::to_string(total) + "+ bytes exceed the limit of " +
                          std::to_string(max_bytes));
    sizes.push_back(static_cast<std::size_t>(len));
  }
  for (int i = 0; i < n_replies; ++i) in.read_int32("reply length");
  if (total > in.remaining_hint())
    throw ProtocolError("message index: " + std::to_string(total) + " bytes announced, only " +
                        std::to_string(in.remaining_hint()) + " left");
  // Read in bounded steps, so a lying index cannot make us allocate its whole claim up front.
  std::string body;
  constexpr std::size_t kStep = std::size_t{1} << 20;
  while (body.size() < total) {
    const std::size_t n = std::min(kStep, total - body.size());
    const std::size_t at = body.size();
    body.resize(at + n);
    in.read(body.data() + at, n, "message body");
  }
  std::size_t used = 0;
  Message m;
  m.command = PortCommand::decode(body, &used);
  m.payload = body.substr(used);
  // Keep the sender's split of the data (after the command), for inspection and re-encoding.
  std::size_t skip = used;
  for (std::size_t s : sizes) {
    const std::size_t take = skip >= s ? 0 : s - skip;
    skip = skip >= s ? skip - s : 0;
    if (take) m.block_sizes.push_back(take);
  }
  return m;
}

std::string encode_ack() { return yarp_int(0); }

void read_ack(ByteSource& in) {
  const std::int32_t k = read_yarp_int(in, "ack");
  if (k < 0 || k > 65536) throw ProtocolError("ack: length " + std::to_string(k) + " is absurd");
  if (k) in.read_string(static_cast<std::size_t>(k), "ack body");
}

double epoch_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace cgpip::yarp
