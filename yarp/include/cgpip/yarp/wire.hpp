#pragma once
// YARP connection framing (ROBOT-INTERFACES.md 1b, 1c), independent of sockets so fixtures can be decoded from memory:
//   - YarpInt(n) = 'Y' 'A' n(LE int32) 'R' 'P'; carrier magics are YarpInt(7777 + code), +128 with acks;
//   - tcp/fast_tcp sender specifier: int32 strlen+1, name, NUL; the receiver answers YarpInt(its port);
//     text/text_ack: "CONNECT "/"CONNACK " name CRLF, answered by "Welcome name\r\n";
//   - each tcp message: YarpInt(10), a 10-byte index (block count, reply count, 8 x FF), the block
//     lengths, the reply lengths, then the blocks: an 8-byte port command ([len] 7E CH 00 01, plus a
//     NUL-terminated string when CH=0) followed by the data; acks are YarpInt(k) + k bytes.
// An envelope travels as a CH=0 command string "D <stamp>" (or "d ..." when a reply is wanted).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cgpip/yarp/bytes.hpp"

namespace cgpip::yarp {

std::string yarp_int(std::int32_t n);
std::int32_t parse_yarp_int(std::string_view bytes8, const char* what);  // throws on bad 'YA'..'RP'
std::int32_t read_yarp_int(ByteSource& in, const char* what);

enum class Carrier { tcp, fast_tcp, text, text_ack, name_ser, udp, mcast, shmem, local };
std::string carrier_magic(Carrier c);  // the 8 bytes a sender opens with
std::optional<Carrier> identify_carrier(std::string_view bytes8);
const char* carrier_name(Carrier c);
std::optional<Carrier> carrier_from_name(std::string_view name);
inline bool carrier_has_acks(Carrier c) { return c == Carrier::tcp || c == Carrier::text_ack; }
inline bool carrier_is_text(Carrier c) { return c == Carrier::text || c == Carrier::text_ack; }

// Magic + sender specifier, as the connecting side sends it.
std::string encode_handshake(Carrier c, std::string_view sender_name);
// What the accepting side answers (YarpInt(port) for tcp, "Welcome name\r\n" for text_ack, nothing for text).
std::string handshake_reply(Carrier c, std::string_view sender_name, std::int32_t local_port);

struct Handshake {
  Carrier carrier;
  std::string sender;  // without the NUL; a name without '/' belongs to no port
};
// Reads magic + specifier. For name_ser the specifier is not read (the rest is a command line).
Handshake read_handshake(ByteSource& in);

// Reads up to '\n' (dropping "\r\n"/"\n"); a line longer than max is a ProtocolError.
std::string read_line(ByteSource& in, std::size_t max, const char* what);

// A yarp::os::Stamp as text: "%d %.15g" (Stamp.cpp), e.g. "163 1797164468.28251".
struct Stamp {
  std::int32_t seq = 0;
  double time = 0;
  std::string text() const;
  static std::optional<Stamp> parse(std::string_view text);
  friend bool operator==(const Stamp&, const Stamp&) = default;
};

// The clocks behind stamps and timing: wall-clock seconds since the epoch (what YARP stamps carry), and a
// monotonic nanosecond count for intervals.
double epoch_seconds();
std::int64_t steady_ns();

// The first block of every message.
struct PortCommand {
  char key = 'D';    // D d a r q / ! ~ * ...
  std::string text;  // set for CH=0 commands: the whole string ("D 163 ...", "q", "/dest")

  static PortCommand simple(char key) { return {key, {}}; }
  static PortCommand with_text(std::string text);  // CH=0; key = text[0]
  // The envelope of a D/d command (the text after "D "), if any.
  std::optional<std::string> envelope() const;
  std::string encode() const;
  // Parses a command at the front of `block`; `consumed` gets its length (8, or 8 + string + NUL).
  static PortCommand decode(std::string_view block, std::size_t* consumed);
};

struct Message {
  PortCommand command;
  std::string payload;                   // the data after the command (Bottle, image header + pixels, ...)
  std::vector<std::size_t> block_sizes;  // how payload is split into index blocks; empty = one block
  // Command and payload in a single index block (the spec's native-sender example). YARP itself gives
  // the command its own block; receivers only sum the lengths, so both are valid.
  bool single_block = false;

  // Data with an optional envelope: 'D' (no reply) or 'd' (reply expected).
  static Message data(std::string payload, std::optional<std::string> envelope = std::nullopt, bool reply = false);
  std::optional<std::string> envelope() const { return command.envelope(); }
};

inline constexpr std::size_t kMaxMessageBytes = std::size_t{256} << 20;

std::string encode_message(const Message& m);
// Reads one indexed message (YarpInt(10) first). Lengths are checked against max_bytes before reading.
Message read_message(ByteSource& in, std::size_t max_bytes = kMaxMessageBytes);

std::string encode_ack();  // YarpInt(0), what YARP sends
void read_ack(ByteSource& in);

}  // namespace cgpip::yarp
