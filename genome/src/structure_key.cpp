#include "cgpip/genome/structure_key.hpp"

#include <random>

namespace cgpip {

const StructureKey& process_key_seed() {
  static const StructureKey seed = [] {
    std::random_device entropy;  // the system's entropy source (/dev/urandom on Linux)
    const auto word = [&] { return static_cast<std::uint64_t>(entropy()) << 32 | entropy(); };
    StructureKey k;
    k.hi = word();
    k.lo = word();
    return k;
  }();
  return seed;
}

}  // namespace cgpip
