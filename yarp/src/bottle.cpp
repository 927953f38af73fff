#include "cgpip/yarp/bottle.hpp"

#include <charconv>
#include <cmath>
#include <limits>

namespace cgpip::yarp {

namespace {

// No real Bottle comes near this; a count above it is a corrupt or hostile length, refused before any
// allocation (the memory case is caught earlier by the bytes-left check).
constexpr std::int64_t kMaxItems = std::int64_t{1} << 24;

class Decoder {
 public:
  Decoder(ByteSource& in, YarpVersion v) : in_(in), v_(v) {}

  Bottle top() {
    const std::int32_t code = in_.read_int32("bottle tag");
    if ((code & tag::list) == 0)
      throw ProtocolError("not a Bottle: top-level tag " + std::to_string(code) + " lacks the LIST bit (256)");
    if ((code & tag::dict) != 0) throw ProtocolError("Bottle dictionaries (tag 768) are not supported");
    return list_body(code & 0xFF, 1);
  }

 private:
  Bottle list_body(std::int32_t sub, int depth) {
    if (depth > Bottle::kMaxDepth)
      throw ProtocolError("Bottle nested deeper than " + std::to_string(Bottle::kMaxDepth) + " lists");
    const std::int32_t count = in_.read_int32("list count");
    if (count < 0) throw ProtocolError("negative list count " + std::to_string(count));
    // Every item takes at least one byte, so a count beyond the bytes left is corrupt.
    if (count > kMaxItems || static_cast<std::size_t>(count) > in_.remaining_hint())
      throw ProtocolError("list count " + std::to_string(count) + " is impossible here (" +
                          (in_.remaining_hint() == SIZE_MAX ? std::string("limit ") + std::to_string(kMaxItems)
                                                            : std::to_string(in_.remaining_hint()) + " bytes left") +
                          ")");
    Bottle b;
    for (std::int32_t i = 0; i < count; ++i) {
      const std::int32_t code = sub != 0 ? sub : in_.read_int32("item tag");
      b.add(item(code, depth));
    }
    return b;
  }

  std::string sized(const char* what) {
    const std::int32_t len = in_.read_int32(what);
    if (len < 0) throw ProtocolError(std::string("negative ") + what + " " + std::to_string(len));
    if (len > (std::int32_t{1} << 30)) throw ProtocolError(std::string("absurd ") + what + " " + std::to_string(len));
    return in_.read_string(static_cast<std::size_t>(len), what);
  }

  Value item(std::int32_t code, int depth) {
    if (code == tag::int32) return Value(in_.read_int32("int32"));
    if (code == tag::int64) return Value(in_.read_int64("int64"));
    if (code == tag::float64(v_)) return Value(in_.read_float64("float64"));
    if (code == tag::float32(v_)) return Value(in_.read_float32("float32"));
    if (code == tag::vocab32) return Value(Vocab{static_cast<std::uint32_t>(in_.read_int32("vocab"))});
    if (code == tag::string) {
      std::string s = sized("string length");
      if (!s.empty() && s.back() == '\0') s.pop_back();  // peers before 2.3.72 sent the NUL
      return Value(std::move(s));
    }
    if (code == tag::blob) return Value(Blob{sized("blob length")});
    // Narrow ints have no Value kind of their own; they widen to int32.
    if (code == tag::int8) return Value(static_cast<std::int32_t>(static_cast<std::int8_t>(in_.read_uint8("int8"))));
    if (code == tag::int16) {
      const std::uint8_t lo = in_.read_uint8("int16"), hi = in_.read_uint8("int16");
      return Value(static_cast<std::int32_t>(static_cast<std::int16_t>(lo | (hi << 8))));
    }
    if (v_ == YarpVersion::v4 && code == tag::vocab64_v4) return Value(in_.read_int64("vocab64"));
    if ((code & tag::list) != 0) {
      if ((code & tag::dict) != 0) throw ProtocolError("Bottle dictionaries (tag 768) are not supported");
      return Value(list_body(code & 0xFF, depth + 1));
    }
    throw ProtocolError("unknown Bottle item tag " + std::to_string(code) +
                        (v_ == YarpVersion::v3 ? " (decoding with YARP 3 tags)" : " (decoding with YARP 4 tags)"));
  }

  ByteSource& in_;
  YarpVersion v_;
};

void encode_body(const Value& x, std::string& out, YarpVersion v);

void encode_list(const Bottle& b, std::string& out, YarpVersion v) {
  const std::int32_t sub = b.sub_tag(v);
  put_int32(out, static_cast<std::int32_t>(b.size()));
  for (const Value& x : b) {
    if (sub == 0) put_int32(out, x.tag(v));
    encode_body(x, out, v);
  }
}

void encode_body(const Value& x, std::string& out, YarpVersion v) {
  switch (x.kind()) {
    case Value::Kind::int32:
      put_int32(out, x.as_int32());
      break;
    case Value::Kind::int64:
      put_int64(out, x.as_int64());
      break;
    case Value::Kind::float64:
      put_float64(out, x.as_double());
      break;
    case Value::Kind::float32:
      put_float32(out, static_cast<float>(x.as_double()));
      break;
    case Value::Kind::vocab:
      put_int32(out, static_cast<std::int32_t>(x.as_vocab().code));
      break;
    case Value::Kind::string:
      put_int32(out, static_cast<std::int32_t>(x.as_string().size()));  // no NUL since YARP 2.3.72
      out += x.as_string();
      break;
    case Value::Kind::blob:
      put_int32(out, static_cast<std::int32_t>(x.as_blob().bytes.size()));
      out += x.as_blob().bytes;
      break;
    case Value::Kind::list:
      encode_list(x.as_list(), out, v);
      break;
  }
}

// YARP quotes a string unless it is letters/underscores, with digits, '.' and '-' after the first
// character (Storable.cpp StoreString::toStringNested); "true"/"false" are quoted so they stay strings.
bool needs_quotes(const std::string& s) {
  if (s.empty() || s == "true" || s == "false") return true;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_') continue;
    if (((c >= '0' && c <= '9') || c == '.' || c == '-') && i > 0) continue;
    return true;
  }
  return false;
}

std::string quote(const std::string& s) {
  std::string r = "\"";
  for (char c : s) {
    if (c == '\n') {
      r += "\\n";
    } else if (c == '\r') {
      r += "\\r";
    } else if (c == '\0') {
      r += "\\0";
    } else {
      if (c == '\\' || c == '"') r += '\\';
      r += c;
    }
  }
  return r + "\"";
}

template <typename T>
std::string shortest(T x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";  // so it reads back as a float
  return s;
}

// A bare token becomes a number, a bool vocab or a string, as BottleImpl::smartAdd decides.
Value classify(std::string_view t) {
  if (t == "true") return Value(Vocab{'1'});
  if (t == "false") return Value(Vocab{0});
  if (t == "null") return Value(vocab("null"));
  const char c = t[0];
  const bool numeric_start =
      (c >= '0' && c <= '9') || c == '+' || c == '-' || (c == '.' && t.size() > 1) || t == "inf" || t == "nan";
  if (!numeric_start) return Value(std::string(t));
  std::string_view body = t;
  if (body[0] == '+') body.remove_prefix(1);
  bool neg = false;
  std::string_view digits = body;
  if (!digits.empty() && digits[0] == '-') {
    neg = true;
    digits.remove_prefix(1);
  }
  int base = 10;
  if (digits.size() > 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
    base = 16;
    digits.remove_prefix(2);
  }
  if (!digits.empty() && digits[0] != '-' && digits[0] != '+') {
    std::uint64_t u = 0;
    auto r = std::from_chars(digits.data(), digits.data() + digits.size(), u, base);
    if (r.ec == std::errc() && r.ptr == digits.data() + digits.size()) {
      if (!neg && u <= static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max()))
        return Value(static_cast<std::int32_t>(u));
      if (neg && u <= std::uint64_t{1} << 31) return Value(static_cast<std::int32_t>(-static_cast<std::int64_t>(u)));
      if (!neg && u <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
        return Value(static_cast<std::int64_t>(u));
      if (neg && u <= std::uint64_t{1} << 63) return Value(static_cast<std::int64_t>(0 - u));
    }
  }
  if (base == 10 && !body.empty()) {
    double d = 0;
    auto r = std::from_chars(body.data(), body.data() + body.size(), d);
    if (r.ec == std::errc() && r.ptr == body.data() + body.size()) return Value(d);
  }
  return Value(std::string(t));
}

class TextParser {
 public:
  explicit TextParser(std::string_view s) : s_(s) {}

  Bottle items(bool nested, int depth) {
    if (depth > Bottle::kMaxDepth)
      throw ProtocolError("Bottle text nested deeper than " + std::to_string(Bottle::kMaxDepth) + " lists");
    Bottle b;
    for (;;) {
      while (i_ < s_.size() && is_space(s_[i_])) ++i_;
      if (i_ == s_.size()) {
        if (nested) throw ProtocolError("Bottle text: unclosed '(' in \"" + excerpt() + "\"");
        return b;
      }
      const char c = s_[i_];
      if (c == ')') {
        if (!nested) throw ProtocolError("Bottle text: unmatched ')' at column " + std::to_string(i_));
        ++i_;
        return b;
      }
      if (c == '(') {
        ++i_;
        b.add(items(true, depth + 1));
      } else if (c == '[') {
        const std::string inner = until(']', "vocab");
        if (inner.size() > 4) throw ProtocolError("Bottle text: vocab [" + inner + "] is longer than 4 characters");
        b.add(vocab(inner));
      } else if (c == '{') {
        b.add(blob(until('}', "blob")));
      } else if (c == '"') {
        b.add(quoted());
      } else {
        const std::size_t start = i_;
        while (i_ < s_.size() && !is_space(s_[i_]) && s_[i_] != '(' && s_[i_] != ')' && s_[i_] != '"') ++i_;
        b.add(classify(s_.substr(start, i_ - start)));
      }
    }
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ','; }
  std::string excerpt() const { return std::string(s_.substr(0, 60)) + (s_.size() > 60 ? "..." : ""); }

  std::string until(char close, const char* what) {
    const std::size_t end = s_.find(close, i_ + 1);
    if (end == std::string_view::npos)
      throw ProtocolError(std::string("Bottle text: unclosed ") + what + " at column " + std::to_string(i_));
    std::string inner(s_.substr(i_ + 1, end - i_ - 1));
    i_ = end + 1;
    return inner;
  }

  static Blob blob(const std::string& inner) {
    Blob out;
    std::size_t i = 0;
    while (i < inner.size()) {
      while (i < inner.size() && is_space(inner[i])) ++i;
      if (i == inner.size()) break;
      unsigned v = 0;
      auto r = std::from_chars(inner.data() + i, inner.data() + inner.size(), v);
      if (r.ec != std::errc() || v > 255)
        throw ProtocolError("Bottle text: blob byte is not 0..255 in {" + inner + "}");
      out.bytes.push_back(static_cast<char>(v));
      i = static_cast<std::size_t>(r.ptr - inner.data());
    }
    return out;
  }

  std::string quoted() {
    std::string r;
    ++i_;  // opening quote
    while (i_ < s_.size()) {
      char c = s_[i_++];
      if (c == '"') return r;
      if (c == '\\') {
        if (i_ == s_.size()) break;
        c = s_[i_++];
        r += c == 'n' ? '\n' : c == 'r' ? '\r' : c == '0' ? '\0' : c;
      } else {
        r += c;
      }
    }
    throw ProtocolError("Bottle text: unterminated string in \"" + excerpt() + "\"");
  }

  std::string_view s_;
  std::size_t i_ = 0;
};

}  // namespace

std::string vocab_text(Vocab v) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((v.code >> (8 * i)) & 0xFF);
    if (c == 0) break;
    s += c;
  }
  return s;
}

const char* kind_name(Value::Kind k) {
  switch (k) {
    case Value::Kind::int32:
      return "int32";
    case Value::Kind::int64:
      return "int64";
    case Value::Kind::float64:
      return "float64";
    case Value::Kind::float32:
      return "float32";
    case Value::Kind::vocab:
      return "vocab";
    case Value::Kind::string:
      return "string";
    case Value::Kind::blob:
      return "blob";
    case Value::Kind::list:
      return "list";
  }
  return "?";
}

std::string float_text(double x) { return shortest(x); }

Bottle::Bottle(std::initializer_list<Value> items) : items_(items) {}
Bottle& Bottle::add(Value v) {
  items_.push_back(std::move(v));
  return *this;
}
bool operator==(const Bottle& a, const Bottle& b) { return a.items_ == b.items_; }

std::int32_t Bottle::sub_tag(YarpVersion v) const {
  if (items_.empty()) return 0;
  const std::int32_t c = items_.front().tag(v);
  if ((c & (tag::list | tag::dict)) != 0) return 0;
  for (const Value& x : items_)
    if (x.tag(v) != c) return 0;
  return c;
}

std::string Bottle::encode(YarpVersion v) const {
  std::string out;
  put_int32(out, tag::list | sub_tag(v));
  encode_list(*this, out, v);
  return out;
}

Bottle Bottle::read_from(ByteSource& in, YarpVersion v, std::size_t max_bytes) {
  LimitedSource limited(in, max_bytes, "Bottle");
  return Decoder(limited, v).top();
}

Bottle Bottle::decode(std::string_view bytes, YarpVersion v, std::size_t* consumed) {
  MemorySource in(bytes);
  Bottle b = Decoder(in, v).top();  // bounded by the bytes themselves
  if (consumed) *consumed = in.position();
  return b;
}

std::string Bottle::to_text() const {
  std::string s;
  for (std::size_t i = 0; i < items_.size(); ++i) {
    if (i) s += ' ';
    s += items_[i].to_text();
  }
  return s;
}

Bottle Bottle::from_text(std::string_view text) { return TextParser(text).items(false, 0); }

bool Bottle::text_is_complete(std::string_view text) {
  bool quoted = false, back = false;
  int paren = 0, brace = 0;
  for (char c : text) {
    if (back) {
      back = false;
      continue;
    }
    if (c == '\\') {
      back = true;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (!quoted) {
      paren += c == '(' ? 1 : c == ')' ? -1 : 0;
      brace += c == '{' ? 1 : c == '}' ? -1 : 0;
    }
  }
  return !quoted && paren <= 0 && brace <= 0;
}

namespace {
[[noreturn]] void wrong_kind(Value::Kind have, const char* want) {
  throw ProtocolError(std::string("Bottle item is a ") + kind_name(have) + ", expected " + want);
}
}  // namespace

std::int32_t Value::as_int32() const {
  if (is_int32()) return std::get<std::int32_t>(v_);
  if (is_int64()) {
    const std::int64_t x = std::get<std::int64_t>(v_);
    if (x >= std::numeric_limits<std::int32_t>::min() && x <= std::numeric_limits<std::int32_t>::max())
      return static_cast<std::int32_t>(x);
    throw ProtocolError("Bottle item " + std::to_string(x) + " does not fit an int32");
  }
  wrong_kind(kind(), "int32");
}
std::int64_t Value::as_int64() const {
  if (is_int32()) return std::get<std::int32_t>(v_);
  if (is_int64()) return std::get<std::int64_t>(v_);
  wrong_kind(kind(), "an integer");
}
double Value::as_double() const {
  if (is_float64()) return std::get<double>(v_);
  if (is_float32()) return std::get<float>(v_);
  if (is_integer()) return static_cast<double>(as_int64());
  wrong_kind(kind(), "a number");
}
Vocab Value::as_vocab() const {
  if (is_vocab()) return std::get<Vocab>(v_);
  wrong_kind(kind(), "vocab");
}
Vocab Value::as_vocab_lenient() const {
  if (is_vocab()) return std::get<Vocab>(v_);
  if (is_string() && as_string().size() <= 4) return vocab(as_string());
  wrong_kind(kind(), "vocab (or a string of up to 4 characters)");
}
const std::string& Value::as_string() const {
  if (is_string()) return std::get<std::string>(v_);
  wrong_kind(kind(), "string");
}
const Blob& Value::as_blob() const {
  if (is_blob()) return std::get<Blob>(v_);
  wrong_kind(kind(), "blob");
}
const Bottle& Value::as_list() const {
  if (is_list()) return std::get<Bottle>(v_);
  wrong_kind(kind(), "list");
}

std::int32_t Value::tag(YarpVersion v) const {
  switch (kind()) {
    case Kind::int32:
      return tag::int32;
    case Kind::int64:
      return tag::int64;
    case Kind::float64:
      return tag::float64(v);
    case Kind::float32:
      return tag::float32(v);
    case Kind::vocab:
      return tag::vocab32;
    case Kind::string:
      return tag::string;
    case Kind::blob:
      return tag::blob;
    case Kind::list:
      return tag::list | as_list().sub_tag(v);
  }
  return 0;
}

std::string Value::to_text() const {
  switch (kind()) {
    case Kind::int32:
      return std::to_string(std::get<std::int32_t>(v_));
    case Kind::int64:
      return std::to_string(std::get<std::int64_t>(v_));
    case Kind::float64:
      return shortest(std::get<double>(v_));
    case Kind::float32:
      return shortest(std::get<float>(v_));
    case Kind::vocab: {
      const Vocab x = std::get<Vocab>(v_);
      if (x.code == 0) return "false";  // YARP's bools are the vocabs 0 and '1'
      if (x.code == '1') return "true";
      std::string s(1, '[');  // built by appending: GCC 12 warns falsely on "[" + std::string
      s += vocab_text(x);
      s += ']';
      return s;
    }
    case Kind::string: {
      const std::string& s = std::get<std::string>(v_);
      return needs_quotes(s) ? quote(s) : s;
    }
    case Kind::blob: {
      std::string s = "{";
      const std::string& b = std::get<Blob>(v_).bytes;
      for (std::size_t i = 0; i < b.size(); ++i) {
        if (i) s += ' ';
        s += std::to_string(static_cast<unsigned char>(b[i]));
      }
      return s + "}";
    }
    case Kind::list: {
      std::string s(1, '(');
      s += std::get<Bottle>(v_).to_text();
      s += ')';
      return s;
    }
  }
  return {};
}

std::optional<YarpVersion> version_evidence(std::string_view bytes) {
  const auto reads = [&](YarpVersion v) {
    try {
      std::size_t used = 0;
      Bottle::decode(bytes, v, &used);
      return used == bytes.size();
    } catch (const ProtocolError&) {
      return false;
    }
  };
  const bool v3 = reads(YarpVersion::v3), v4 = reads(YarpVersion::v4);
  if (v3 == v4) return std::nullopt;
  return v3 ? YarpVersion::v3 : YarpVersion::v4;
}

void VersionGuess::observe(std::string_view bytes) {
  if (settled_ || bytes.size() > kMaxObservedBytes) return;
  if (const auto v = version_evidence(bytes)) {
    version_ = *v;
    settled_ = true;
  }
}

}  // namespace cgpip::yarp
