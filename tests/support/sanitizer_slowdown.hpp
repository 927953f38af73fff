#pragma once
// Sanitizer builds (-O0, instrumented) run rendering, filters and evolution several times slower. Tests
// that wait on real processes or streams stretch their waits by this factor, so they check behaviour,
// not speed.

#include <chrono>

namespace cgpip::test {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr int kSlowdown = 5;
#else
inline constexpr int kSlowdown = 1;
#endif

inline std::chrono::milliseconds slow(std::chrono::milliseconds t) { return t * kSlowdown; }

}  // namespace cgpip::test
