#include "cgpip/island/island_pool.hpp"

#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

#include <opencv2/core/utility.hpp>

#include "cgpip/island/island_speed.hpp"

namespace cgpip {

namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kReportEvery = std::chrono::milliseconds(500);
constexpr auto kIdlePoll = std::chrono::milliseconds(50);

struct IslandTotals {
  std::vector<IslandReport> runs;
  EvaluatorStats stats;
  std::size_t peak_cache_bytes = 0;
};

// One island's life: wait for a job, evolve it until it ends or the island is moved, and again.
// `stop_flag` is the caller's flag, `abort` another island's failure; either ends this island.
void island_loop(JobSource& source, const IslandPoolSettings& settings, int k, const std::atomic<bool>& stop_flag,
                 const std::atomic<bool>& abort, IslandTotals& totals) {
  const auto stopping = [&] {
    return stop_flag.load(std::memory_order_relaxed) || abort.load(std::memory_order_relaxed);
  };
  const std::string id = settings.id_prefix + std::to_string(k);
  // Measured before the first heartbeat, so the server shares this island by its speed from the start; again
  // after each job, as the machine's load may have changed meanwhile.
  double speed = measure_island_speed();
  auto last_report = Clock::now() - kReportEvery;
  auto report = [&](std::int64_t job, std::uint64_t evaluations, double fitness) {
    const auto now = Clock::now();
    if (now - last_report < kReportEvery) return;
    last_report = now;
    source.report({id, job, evaluations, fitness, speed});
  };
  while (!stopping()) {
    report(0, 0, 1.0);
    const std::optional<JobBrief> brief = source.assigned(id);
    if (!brief) {
      std::this_thread::sleep_for(kIdlePoll);
      continue;
    }
    EvaluatorOptions evaluator_options = settings.evaluator;
    evaluator_options.aggregate = brief->search.aggregate;
    Evaluator evaluator(*brief->training, brief->fitness, evaluator_options);
    IslandSettings is;
    is.graph_length = brief->graph_length;
    is.sync_interval = brief->sync_interval;
    is.max_generations = settings.max_generations;
    is.strategy.parsimony = brief->search.parsimony;
    is.strategy.parsimony_price = brief->search.parsimony_price;
    is.strategy.time_objective = brief->search.time_objective;
    is.restart_after = brief->search.restart_after;
    is.strategy.early_rejection = settings.early_rejection;
    // A filter (Type A) makes no mask, so it has no endpoint to choose.
    if (brief->fitness == FitnessType::mcc) is.strategy.mutation.endpoints = brief->search.endpoints;
    Island island(id, evaluator, source.coordinator(id, brief->id),
                  Rng::derive(brief->seed, settings.first_stream + static_cast<std::uint64_t>(k)), is);
    if (settings.log) settings.log(id + ": working on job " + std::to_string(brief->id));
    bool moved = false;
    const IslandReport run = island.run([&] {
      report(brief->id, evaluator.stats().evaluations, island.best().fitness());
      moved = !source.still_assigned(id, brief->id);
      return stopping() || moved;
    });
    if (settings.log)
      settings.log(id + ": left job " + std::to_string(brief->id) + " after " + std::to_string(run.generations) +
                   " generations, " + std::to_string(run.evaluations) + " evaluations, fitness " +
                   std::to_string(run.fitness) +
                   (run.restarts ? ", " + std::to_string(run.restarts) + " restarts" : std::string()) +
                   (moved        ? " (moved)"
                    : stopping() ? " (stopping)"
                                 : " (job ended)"));
    totals.runs.push_back(run);
    speed = measure_island_speed();
    add_counters(totals.stats, evaluator.stats());
    totals.peak_cache_bytes = std::max(totals.peak_cache_bytes, evaluator.cache().peak_bytes());
    // The job told this island to stop, but the server may not have moved it yet: do not start the
    // same job over, wait for the move.
    while (!stopping() && !moved && source.still_assigned(id, brief->id)) {
      report(brief->id, evaluator.stats().evaluations, run.fitness);
      std::this_thread::sleep_for(kIdlePoll);
    }
  }
}

}  // namespace

std::uint64_t IslandPoolReport::evaluations() const {
  std::uint64_t n = 0;
  for (const IslandReport& r : runs) n += r.evaluations;
  return n;
}

IslandPoolReport run_island_pool(JobSource& source, const IslandPoolSettings& settings, const std::atomic<bool>& stop) {
  // Parallelism comes from islands, one thread each; OpenCV's own threads would only compete with them
  // and make timings noisy.
  cv::setNumThreads(1);
  const int n = settings.islands < 1 ? 1 : settings.islands;
  std::vector<IslandTotals> totals(static_cast<std::size_t>(n));
  std::exception_ptr failure;
  std::mutex failure_mutex;
  std::atomic<bool> abort{false};
  std::vector<std::thread> threads;
  for (int k = 0; k < n; ++k)
    threads.emplace_back([&, k] {
      try {
        island_loop(source, settings, k, stop, abort, totals[static_cast<std::size_t>(k)]);
      } catch (...) {
        std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        abort = true;
      }
    });
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  IslandPoolReport report;
  for (const IslandTotals& t : totals) {
    report.runs.insert(report.runs.end(), t.runs.begin(), t.runs.end());
    add_counters(report.stats, t.stats);
    report.peak_cache_bytes += t.peak_cache_bytes;
  }
  return report;
}

}  // namespace cgpip
