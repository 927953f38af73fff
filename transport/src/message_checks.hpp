#pragma once
// The checks every received message goes through, shared by the sync and the cluster messages.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include <nlohmann/json.hpp>

#include "cgpip/genome/genome_json.hpp"
#include "cgpip/transport/messages.hpp"

namespace cgpip::transport::detail {

// DDS message structs hold mutable char pointers even for text they only read.
inline char* c_text(std::string& s) { return s.data(); }

inline void check_version(std::uint32_t version) {
  if (version != kProtocolVersion)
    throw MessageError("protocol version " + std::to_string(version) + ", this build speaks " +
                       std::to_string(kProtocolVersion));
}

// Reads no further than `limit` + 1 bytes, so an unterminated or huge string costs nothing.
inline std::string bounded(const char* text, std::size_t limit, const char* field) {
  if (!text) throw MessageError(std::string(field) + ": missing");
  const std::size_t n = strnlen(text, limit + 1);
  if (n > limit) throw MessageError(std::string(field) + ": longer than " + std::to_string(limit) + " bytes");
  return std::string(text, n);
}

// An id: not empty, and bounded.
inline std::string id_of(const char* text, const char* field) {
  std::string id = bounded(text, kMaxIdBytes, field);
  if (id.empty()) throw MessageError(std::string(field) + ": empty");
  return id;
}

inline Genome genome_of(const char* text) {
  const std::string json = bounded(text, kMaxGenomeBytes, "genome");
  try {
    return genome_from_json(parse_bounded_json(json));
  } catch (const JsonInputError& e) {
    throw MessageError(std::string("genome: ") + e.what());
  } catch (const GenomeFormatError& e) {
    throw MessageError(e.what());
  }
}

inline double fitness_of(double f) {
  if (!std::isfinite(f) || f < 0.0) throw MessageError("fitness " + std::to_string(f) + " is not a finite value >= 0");
  return f;
}

}  // namespace cgpip::transport::detail
