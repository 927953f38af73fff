#include "cgpip/yarp/bytes.hpp"

#include <bit>
#include <cstdio>

namespace cgpip::yarp {

static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big);

namespace {
template <typename T>
T load_le(const unsigned char* p) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v |= std::uint64_t{p[i]} << (8 * i);
  if constexpr (sizeof(T) == 4) {
    return std::bit_cast<T>(static_cast<std::uint32_t>(v));
  } else {
    return std::bit_cast<T>(v);
  }
}
template <typename T>
void store_le(std::string& out, T value) {
  std::uint64_t v;
  if constexpr (sizeof(T) == 4) {
    v = std::bit_cast<std::uint32_t>(value);
  } else {
    v = std::bit_cast<std::uint64_t>(value);
  }
  for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
}  // namespace

std::int32_t ByteSource::read_int32(const char* what) {
  unsigned char b[4];
  read(b, 4, what);
  return load_le<std::int32_t>(b);
}
std::int64_t ByteSource::read_int64(const char* what) {
  unsigned char b[8];
  read(b, 8, what);
  return load_le<std::int64_t>(b);
}
double ByteSource::read_float64(const char* what) {
  unsigned char b[8];
  read(b, 8, what);
  return load_le<double>(b);
}
float ByteSource::read_float32(const char* what) {
  unsigned char b[4];
  read(b, 4, what);
  return load_le<float>(b);
}
std::uint8_t ByteSource::read_uint8(const char* what) {
  unsigned char b;
  read(&b, 1, what);
  return b;
}
std::string ByteSource::read_string(std::size_t n, const char* what) {
  if (n > remaining_hint())
    throw ProtocolError(std::string(what) + ": length " + std::to_string(n) + " exceeds the " +
                        std::to_string(remaining_hint()) + " bytes left");
  std::string s(n, '\0');
  if (n) read(s.data(), n, what);
  return s;
}

void LimitedSource::read(void* out, std::size_t n, const char* what) {
  if (n > left_)
    throw ProtocolError(std::string(what) + ": " + what_ + " longer than the bytes it may take (" +
                        std::to_string(left_) + " left)");
  in_.read(out, n, what);
  left_ -= n;
}

void MemorySource::read(void* out, std::size_t n, const char* what) {
  if (n > remaining())
    throw ProtocolError(std::string("truncated input: ") + what + " needs " + std::to_string(n) + " bytes at offset " +
                        std::to_string(pos_) + ", only " + std::to_string(remaining()) + " left");
  std::memcpy(out, bytes_.data() + pos_, n);
  pos_ += n;
}

void put_int32(std::string& out, std::int32_t v) { store_le(out, v); }
void put_int64(std::string& out, std::int64_t v) { store_le(out, v); }
void put_float64(std::string& out, double v) { store_le(out, v); }
void put_float32(std::string& out, float v) { store_le(out, v); }
std::int32_t get_int32(const void* p) { return load_le<std::int32_t>(static_cast<const unsigned char*>(p)); }

std::string hex_preview(std::string_view bytes, std::size_t max) {
  std::string s;
  char buf[4];
  for (std::size_t i = 0; i < bytes.size() && i < max; ++i) {
    std::snprintf(buf, sizeof buf, "%02X", static_cast<unsigned char>(bytes[i]));
    if (i) s += ' ';
    s += buf;
  }
  if (bytes.size() > max) s += " ...";
  return s;
}

}  // namespace cgpip::yarp
