#include "cgpip/island/archipelago.hpp"

#include <exception>
#include <mutex>
#include <string>
#include <thread>

#include <opencv2/core/utility.hpp>

namespace cgpip {

std::uint64_t ArchipelagoReport::evaluations() const {
  std::uint64_t n = 0;
  for (const IslandReport& r : islands) n += r.evaluations;
  return n;
}

ArchipelagoReport run_archipelago(std::span<const Sample> training, FitnessType type, Coordinator& coordinator,
                                  const ArchipelagoSettings& settings) {
  // Parallelism comes from islands, one thread each; OpenCV's own threads would only compete with them
  // and make timings noisy.
  cv::setNumThreads(1);
  const int n = settings.islands < 1 ? 1 : settings.islands;
  ArchipelagoReport report;
  report.islands.resize(static_cast<std::size_t>(n));
  std::vector<EvaluatorStats> stats(static_cast<std::size_t>(n));
  std::vector<std::size_t> peaks(static_cast<std::size_t>(n));
  std::exception_ptr failure;
  std::mutex failure_mutex;
  std::atomic<bool> abort{false};

  auto work = [&](int k) {
    try {
      Evaluator evaluator(training, type, settings.evaluator);
      Island island("island-" + std::to_string(k), evaluator, coordinator,
                    Rng::derive(settings.seed, static_cast<std::uint64_t>(k)), settings.island);
      // The islands stop when the coordinator says so, or at once when another island failed.
      report.islands[static_cast<std::size_t>(k)] = island.run(&abort, settings.start);
      stats[static_cast<std::size_t>(k)] = evaluator.stats();
      peaks[static_cast<std::size_t>(k)] = evaluator.cache().peak_bytes();
    } catch (...) {
      std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      abort = true;
    }
  };
  std::vector<std::thread> threads;
  for (int k = 0; k < n; ++k) threads.emplace_back(work, k);
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);

  for (int k = 0; k < n; ++k) {
    add_counters(report.stats, stats[static_cast<std::size_t>(k)]);
    report.peak_cache_bytes += peaks[static_cast<std::size_t>(k)];
  }
  return report;
}

}  // namespace cgpip
