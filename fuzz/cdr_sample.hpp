#pragma once
// A DDS sample as a reader gets it: CDR bytes checked by Cyclone's own normalizer (what a reader runs on
// every sample from the network before it is read), then read into the generated C struct. The fuzzers
// and the seed writer share it, so a seed is exactly what the harness reads.

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>

namespace cgpip::fuzz {

inline constexpr std::uint32_t kXcdr1 = 1;  // plain CDR, as Cyclone 0.10 sends these types

// Owns one sample of `desc`'s type, read from `bytes`; empty when the normalizer refuses them.
class CdrSample {
 public:
  CdrSample(const dds_topic_descriptor_t& desc, const unsigned char* bytes, std::size_t size) : desc_(desc) {
    if (size > UINT32_MAX) return;
    // Normalizing works in place and needs the alignment a receive buffer has.
    buffer_.reset(new std::uint64_t[size / 8 + 1]);
    std::memcpy(buffer_.get(), bytes, size);
    std::uint32_t offset = 0;
    char* data = reinterpret_cast<char*>(buffer_.get());
    const auto n = static_cast<std::uint32_t>(size);
    if (!dds_stream_normalize_data(data, &offset, n, false, kXcdr1, desc.m_ops)) return;
    sample_.reset(new std::uint64_t[desc.m_size / 8 + 1]());
    dds_istream_t in;
    dds_istream_init(&in, n, data, kXcdr1);
    dds_stream_read(&in, reinterpret_cast<char*>(sample_.get()), desc.m_ops);
    dds_istream_fini(&in);
  }
  ~CdrSample() {
    if (sample_) dds_stream_free_sample(sample_.get(), desc_.m_ops);
  }
  CdrSample(const CdrSample&) = delete;
  CdrSample& operator=(const CdrSample&) = delete;

  template <typename Message>
  const Message* get() const {
    return reinterpret_cast<const Message*>(sample_.get());
  }

 private:
  const dds_topic_descriptor_t& desc_;
  std::unique_ptr<std::uint64_t[]> buffer_, sample_;
};

// The CDR bytes of `message`, as a writer would send them.
inline std::string to_cdr(const dds_topic_descriptor_t& desc, const void* message) {
  dds_ostream_t out;
  dds_ostream_init(&out, 0, kXcdr1);
  dds_stream_write(&out, static_cast<const char*>(message), desc.m_ops);
  std::string bytes(reinterpret_cast<const char*>(out.m_buffer), out.m_index);
  dds_ostream_fini(&out);
  return bytes;
}

}  // namespace cgpip::fuzz
