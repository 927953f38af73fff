#pragma once
// A 128-bit structural hash. Two subgraphs that compute the same thing the same way (same functions,
// same genes read, same inputs) get the same key wherever they sit in whichever genome; this is what
// phenotype identity and the evaluator's cache are keyed on. 128 bits make an accidental collision
// negligible over billions of evaluations.

#include <cstdint>
#include <cstring>
#include <functional>

namespace cgpip {

struct StructureKey {
  std::uint64_t hi = 0, lo = 0;
  bool operator==(const StructureKey&) const = default;

  StructureKey& mix(std::uint64_t v) {
    hi = avalanche(hi ^ (v + 0x9e3779b97f4a7c15ULL + (hi << 6) + (hi >> 2)));
    lo = avalanche(lo + 0xd6e8feb86659fd93ULL * (v ^ 0x2545f4914f6cdd1dULL) + (lo >> 29));
    return *this;
  }
  StructureKey& mix(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    return mix(bits);
  }
  StructureKey& mix(const StructureKey& k) { return mix(k.hi).mix(k.lo); }

 private:
  static std::uint64_t avalanche(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
};

// Where every structure key of this process starts (plane_key, and the operations' keys through their inputs):
// drawn at random once per process. The mix above is fast, not cryptographic, and genomes come from network peers
// and shared files; the evaluator recalls results by these keys (node_cache.hpp, program_memo.hpp), so a peer
// that could build two programs of one key could have the server score one program by another's images. A key
// that starts from a secret cannot be aimed at. Keys never leave the process, so nothing needs them to agree
// between processes, and only equality, never order, decides anything: a run is the same whatever the secret.
const StructureKey& process_key_seed();

struct StructureKeyHash {
  std::size_t operator()(const StructureKey& k) const noexcept { return static_cast<std::size_t>(k.lo ^ k.hi); }
};

}  // namespace cgpip
