#pragma once
// The one loop that takes samples from a DDS reader. Each caller keeps its own checks and counters in
// `each`; only the taking and the returning of loans is here, so that no caller leaks a loan when a
// message throws, or forgets to hand back a batch.

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include <dds/dds.h>

namespace cgpip::transport::detail {

// Cyclone DDS 0.10 keeps one loan per reader and, when it reuses it, sets a pointer for every sample
// the loan holds: as many as the largest take or read on that reader asked for, which may be more
// than this call's batch. So every call has room for the most any call may ask for.
inline constexpr std::size_t kMaxTakeBatch = 16;

// Takes the samples `reader` holds, up to `Batch` at a time, and calls `each(message, info)` on every
// one, also on those without valid data (disposals, writers gone), which `info` tells apart: their
// message holds the key fields only. `each` returns void, or false to stop; the rest of the batch it
// was in is then dropped (taken, not read). Stops when the reader is empty. The loan goes back also
// when `each` throws. Returns how many samples were taken.
template <typename Message, std::size_t Batch, typename Each>
std::size_t take_each(dds_entity_t reader, Each&& each) {
  static_assert(Batch > 0 && Batch <= kMaxTakeBatch);
  using Result = std::invoke_result_t<Each&, const Message&, const dds_sample_info_t&>;
  static_assert(std::is_void_v<Result> || std::is_same_v<Result, bool>, "each returns void or bool");
  std::size_t taken = 0;
  for (;;) {
    std::array<void*, kMaxTakeBatch> samples{};
    std::array<dds_sample_info_t, Batch> infos;
    const dds_return_t n = dds_take(reader, samples.data(), infos.data(), Batch, static_cast<std::uint32_t>(Batch));
    if (n <= 0) return taken;
    struct Loan {
      dds_entity_t reader;
      void** samples;
      dds_return_t n;
      ~Loan() { dds_return_loan(reader, samples, n); }
    } loan{reader, samples.data(), n};
    taken += static_cast<std::size_t>(n);
    for (dds_return_t i = 0; i < n; ++i) {
      const auto& message = *static_cast<const Message*>(samples[static_cast<std::size_t>(i)]);
      const auto& info = infos[static_cast<std::size_t>(i)];
      if constexpr (std::is_void_v<Result>) {
        each(message, info);
      } else if (!each(message, info)) {
        return taken;
      }
    }
  }
}

}  // namespace cgpip::transport::detail
