#pragma once
// yarp::os::Bottle as a plain value: a list of int32, int64, float64, float32, vocab32, string, blob and
// nested lists. Two forms, as on the wire (ROBOT-INTERFACES.md 1d):
//   - binary: LIST|sub, count, items; `sub` is the common tag when every item has the same non-list tag,
//     and then items carry no tags. Float tags moved in YARP 4.0 (FLOAT64 10 -> 20, FLOAT32 128 -> 10),
//     so the codec takes the peer's major version; 3 is the default because the robot runs 3.x.
//   - text: `hello 42 3.5`, `(1 2 3) [vocb] "a string" -7`, as the text carriers and `yarp read` use it.
// Strings are written without a NUL; a trailing NUL from an old peer is stripped on read.

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "cgpip/yarp/bytes.hpp"

namespace cgpip::yarp {

// Which YARP release family a binary peer belongs to: it decides the float tags.
enum class YarpVersion { v3, v4 };

namespace tag {
inline constexpr std::int32_t int8 = 32, int16 = 64, int32 = 1, int64 = 17, vocab32 = 9, vocab64_v4 = 18;
inline constexpr std::int32_t string = 4, blob = 12, list = 256, dict = 512;
inline constexpr std::int32_t float32_v3 = 128, float64_v3 = 10, float32_v4 = 10, float64_v4 = 20;
constexpr std::int32_t float32(YarpVersion v) { return v == YarpVersion::v3 ? float32_v3 : float32_v4; }
constexpr std::int32_t float64(YarpVersion v) { return v == YarpVersion::v3 ? float64_v3 : float64_v4; }
}  // namespace tag

// A vocab32: up to four characters packed a|b<<8|c<<16|d<<24 (Vocab32.h createVocab32).
struct Vocab {
  std::uint32_t code = 0;
  friend bool operator==(const Vocab&, const Vocab&) = default;
};
constexpr Vocab vocab(std::string_view s) {
  std::uint32_t c = 0;
  for (std::size_t i = 0; i < s.size() && i < 4; ++i) c |= std::uint32_t(static_cast<unsigned char>(s[i])) << (8 * i);
  return Vocab{c};
}
std::string vocab_text(Vocab v);  // the characters up to the first NUL

struct Blob {
  std::string bytes;
  friend bool operator==(const Blob&, const Blob&) = default;
};

class Value;

class Bottle {
 public:
  Bottle() = default;
  Bottle(std::initializer_list<Value> items);

  Bottle& add(Value v);
  std::size_t size() const;
  bool empty() const;
  const Value& operator[](std::size_t i) const;
  Value& operator[](std::size_t i);
  const std::vector<Value>& items() const { return items_; }
  std::vector<Value>::const_iterator begin() const;
  std::vector<Value>::const_iterator end() const;
  friend bool operator==(const Bottle&, const Bottle&);

  // Binary form of a top-level Bottle.
  std::string encode(YarpVersion v = YarpVersion::v3) const;
  // Decodes one top-level Bottle from the front of `bytes`; `consumed` (if given) gets its length.
  static Bottle decode(std::string_view bytes, YarpVersion v = YarpVersion::v3, std::size_t* consumed = nullptr);
  // Decodes one top-level Bottle from a stream (an rpc reply has no index, so its length is its content), of
  // at most `max_bytes`: a reply's counts and lengths are refused beyond what is left of them.
  static constexpr std::size_t kMaxStreamBytes = std::size_t{1} << 20;
  static Bottle read_from(ByteSource& in, YarpVersion v = YarpVersion::v3, std::size_t max_bytes = kMaxStreamBytes);

  // Text form, both ways. from_text throws ProtocolError on unbalanced brackets or quotes.
  std::string to_text() const;
  static Bottle from_text(std::string_view text);
  // Whether a text message is finished (no open bracket or quote): the text carrier then stops reading lines.
  static bool text_is_complete(std::string_view text);

  // The common item tag of this list, or 0 (Storable.h subCoder): lists are never specialised.
  std::int32_t sub_tag(YarpVersion v) const;

  static constexpr int kMaxDepth = 32;

 private:
  std::vector<Value> items_;
};

class Value {
 public:
  enum class Kind { int32, int64, float64, float32, vocab, string, blob, list };
  Value() : v_(std::int32_t{0}) {}
  Value(int x) : v_(std::int32_t{x}) {}
  Value(std::int64_t x) : v_(x) {}
  Value(double x) : v_(x) {}
  Value(float x) : v_(x) {}
  Value(Vocab x) : v_(x) {}
  Value(std::string x) : v_(std::move(x)) {}
  Value(const char* x) : v_(std::string(x)) {}
  Value(Blob x) : v_(std::move(x)) {}
  Value(Bottle x) : v_(std::move(x)) {}

  Kind kind() const { return static_cast<Kind>(v_.index()); }
  bool is_int32() const { return kind() == Kind::int32; }
  bool is_int64() const { return kind() == Kind::int64; }
  bool is_integer() const { return is_int32() || is_int64(); }
  bool is_float64() const { return kind() == Kind::float64; }
  bool is_float32() const { return kind() == Kind::float32; }
  bool is_number() const { return is_integer() || is_float64() || is_float32(); }
  bool is_vocab() const { return kind() == Kind::vocab; }
  bool is_string() const { return kind() == Kind::string; }
  bool is_blob() const { return kind() == Kind::blob; }
  bool is_list() const { return kind() == Kind::list; }

  // Typed access; the wrong kind is a ProtocolError naming both kinds (a peer sent something unexpected).
  std::int32_t as_int32() const;
  std::int64_t as_int64() const;  // any integer
  double as_double() const;       // any number
  Vocab as_vocab() const;
  const std::string& as_string() const;
  const Blob& as_blob() const;
  const Bottle& as_list() const;
  // YARP's asVocab() on a string of up to 4 characters, as MoBeE/icVision dispatch on typed commands.
  Vocab as_vocab_lenient() const;

  std::int32_t tag(YarpVersion v) const;  // the binary tag of this item
  std::string to_text() const;            // nested text form (strings quoted when needed, vocabs in [])
  friend bool operator==(const Value&, const Value&) = default;

 private:
  friend class Bottle;
  std::variant<std::int32_t, std::int64_t, double, float, Vocab, std::string, Blob, Bottle> v_;
};

inline std::size_t Bottle::size() const { return items_.size(); }
inline bool Bottle::empty() const { return items_.empty(); }
inline const Value& Bottle::operator[](std::size_t i) const { return items_.at(i); }
inline Value& Bottle::operator[](std::size_t i) { return items_.at(i); }
inline std::vector<Value>::const_iterator Bottle::begin() const { return items_.begin(); }
inline std::vector<Value>::const_iterator Bottle::end() const { return items_.end(); }

const char* kind_name(Value::Kind k);

// Which release family a binary Bottle's bytes can only come from: v4 when they decode under 4.0's tags only
// (a FLOAT64 20 or VOCAB64 18), v3 when under 3.x's only (a FLOAT32 128, or a 10 that reads only as 3.x's
// 8-byte float), nullopt when both read them (no floats, or ambiguous ones) or neither does. The handshake is
// the same in both, so a peer's bytes are the only thing that tells them apart.
std::optional<YarpVersion> version_evidence(std::string_view bottle_bytes);

// A connection's YARP version: the configured default until the peer's bytes settle it (version_evidence),
// then that for the rest of the connection.
class VersionGuess {
 public:
  explicit VersionGuess(YarpVersion fallback) : version_(fallback) {}
  YarpVersion version() const { return version_; }
  bool settled() const { return settled_; }
  // Looks at one message's Bottle bytes, until the version is settled; larger payloads (images, whose
  // headers carry no floats) are not looked at.
  void observe(std::string_view bottle_bytes);
  static constexpr std::size_t kMaxObservedBytes = 64 * 1024;

 private:
  YarpVersion version_;
  bool settled_ = false;
};
// Text of a float64 as YARP writes it: round-trip digits, with ".0" added when it would read back as an int.
std::string float_text(double x);

}  // namespace cgpip::yarp
