#pragma once
// Little-endian byte helpers and the one error type of the YARP client. Every decoder reads through a
// ByteSource, so the same code parses a fixture held in memory and a live TCP stream, and every short
// read or absurd value becomes a ProtocolError that says what was being read, never a crash.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

namespace cgpip::yarp {

// Malformed or unexpected bytes from a peer (truncated, absurd counts, wrong magic, too deep nesting...).
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Anything that can hand over exactly n bytes or throw.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // Reads exactly n bytes into out; throws ProtocolError (or a network error) if they are not there.
  virtual void read(void* out, std::size_t n, const char* what) = 0;
  // Bytes still available, if the source knows (memory does, a socket does not): lets decoders refuse
  // counts that cannot possibly fit before allocating anything.
  virtual std::size_t remaining_hint() const { return SIZE_MAX; }

  std::int32_t read_int32(const char* what);
  std::int64_t read_int64(const char* what);
  double read_float64(const char* what);
  float read_float32(const char* what);
  std::string read_string(std::size_t n, const char* what);
  std::uint8_t read_uint8(const char* what);
};

// A view over bytes in memory (a fixture file, a received payload).
class MemorySource final : public ByteSource {
 public:
  explicit MemorySource(std::string_view bytes) : bytes_(bytes) {}
  void read(void* out, std::size_t n, const char* what) override;
  std::size_t remaining_hint() const override { return bytes_.size() - pos_; }
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  std::string_view rest() const { return bytes_.substr(pos_); }

 private:
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

// At most `limit` bytes of another source: what a decoder reading a live stream, which knows no length of
// its own, may take. Decoders refuse counts and lengths beyond remaining_hint(), so a peer's four-byte lie
// about a length costs nothing.
class LimitedSource final : public ByteSource {
 public:
  LimitedSource(ByteSource& in, std::size_t limit, const char* what) : in_(in), left_(limit), what_(what) {}
  void read(void* out, std::size_t n, const char* what) override;
  std::size_t remaining_hint() const override { return left_ < in_.remaining_hint() ? left_ : in_.remaining_hint(); }

 private:
  ByteSource& in_;
  std::size_t left_;
  const char* what_;
};

// Appenders for building wire bytes in a std::string (bytes, not text).
void put_int32(std::string& out, std::int32_t v);
void put_int64(std::string& out, std::int64_t v);
void put_float64(std::string& out, double v);
void put_float32(std::string& out, float v);
std::int32_t get_int32(const void* p);  // little-endian load

// Printable form of a few bytes for error messages (`59 41 0A ...`).
std::string hex_preview(std::string_view bytes, std::size_t max = 16);

}  // namespace cgpip::yarp
