// Evaluation throughput on the engine's reference workload: the first 10 images by name of
// ../shared/datasets/weizmann_horse at 320x240, graph length 50, MCC fitness, a fixed seed and a fixed
// number of evaluations. It measures, in one run:
//   - one island with the node cache on, and the same island with it off. Cached and uncached
//     evaluation give bit-identical fitness, so both runs follow the same lineage and the ratio is the
//     cache's alone;
//   - two islands run one after the other on one thread, against the same two islands on two threads
//     at once: the parallel throughput ratio on this machine.

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include <algorithm>

#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/functions/function_set.hpp"
#include "cgpip/island/island.hpp"

using namespace cgpip;

namespace {

// Lets each island run exactly its own budget and never hands out individuals: a pure throughput
// measurement, free of the interleaving of real syncs.
class BudgetCoordinator : public Coordinator {
 public:
  explicit BudgetCoordinator(std::uint64_t per_island) : budget_(per_island) {}
  SyncReply sync(const SyncRequest& r) override {
    std::lock_guard lock(mutex_);
    SyncReply reply;
    reply.stop = (used_[r.island] += r.new_evaluations) >= budget_;
    return reply;
  }

 private:
  std::uint64_t budget_;
  std::mutex mutex_;
  std::map<std::string, std::uint64_t> used_;
};

struct Measure {
  double seconds = 0;
  std::uint64_t evaluations = 0, computed = 0;
  EvaluatorStats stats;
  std::size_t peak_cache = 0;
  double fitness = 1;
};

Measure run_island(std::span<const Sample> train, int index, std::uint64_t seed, std::uint64_t budget, bool cache,
                   std::size_t cache_mb, bool profile = false) {
  BudgetCoordinator coordinator(budget);
  Evaluator evaluator(train, FitnessType::mcc, EvaluatorOptions{cache, cache_mb << 20, profile});
  Island island("island-" + std::to_string(index), evaluator, coordinator,
                Rng::derive(seed, static_cast<std::uint64_t>(index)), IslandSettings{});
  const auto t0 = std::chrono::steady_clock::now();
  const IslandReport r = island.run();
  Measure m;
  m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  m.evaluations = r.evaluations;
  m.computed = r.computed;
  m.stats = evaluator.stats();
  m.peak_cache = evaluator.cache().peak_bytes();
  m.fitness = r.fitness;
  return m;
}

void print(const char* label, const Measure& m) {
  std::printf(
      "%-34s %8llu evals %7.2f s %9.1f evals/s  (%llu programs run, %llu ops computed, %llu reused)  best %.4f\n",
      label, static_cast<unsigned long long>(m.evaluations), m.seconds, m.evaluations / m.seconds,
      static_cast<unsigned long long>(m.stats.evaluations),
      static_cast<unsigned long long>(m.stats.operations_computed),
      static_cast<unsigned long long>(m.stats.operations_reused), m.fitness);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Evaluator throughput on the weizmann_horse workload: cache on/off and 1 against 2 islands"};
  std::string dataset = std::string(CGPIP_SHARED_DIR) + "/datasets/weizmann_horse";
  std::uint64_t evaluations = 5000, seed = 2;
  std::size_t cache_mb = 512;
  int repeats = 3;
  app.add_option("--dataset", dataset, "Dataset folder")->capture_default_str();
  app.add_option("--evals", evaluations, "Evaluations per island and run")->capture_default_str();
  app.add_option("--seed", seed, "Seed")->capture_default_str();
  app.add_option("--cache-mb", cache_mb, "Node cache per island")->capture_default_str();
  app.add_option("--repeats", repeats, "Runs of each configuration, the fastest kept")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(1);

  LoadOptions load;
  load.resize = cv::Size(320, 240);
  load.train_count = 10;
  const Dataset d = load_dataset(dataset, load);
  std::printf("workload: %s, %zu images at 320x240, %zu planes, graph length 50, MCC, seed %llu, %llu evaluations\n",
              dataset.c_str(), d.train.size(), d.plane_count(), static_cast<unsigned long long>(seed),
              static_cast<unsigned long long>(evaluations));
  std::printf("machine: %u hardware threads\n\n", std::thread::hardware_concurrency());

  // The machine is shared and noisy: the two configurations run in turn, and each keeps its fastest run.
  Measure on, off;
  for (int r = 0; r < repeats; ++r) {
    const Measure a = run_island(d.train, 0, seed, evaluations, true, cache_mb);
    const Measure b = run_island(d.train, 0, seed, evaluations, false, cache_mb);
    if (r == 0 || a.seconds < on.seconds) on = a;
    if (r == 0 || b.seconds < off.seconds) off = b;
  }
  print("1 island, cache on (fastest run)", on);
  print("1 island, cache off (fastest run)", off);
  std::printf("  same lineage: %s (best fitness %.6f vs %.6f)\n", on.fitness == off.fitness ? "yes" : "NO", on.fitness,
              off.fitness);
  std::printf("  cache on/off throughput ratio: %.2f\n",
              (on.evaluations / on.seconds) / (off.evaluations / off.seconds));
  std::printf("  mean operations per program run: %.2f\n",
              static_cast<double>(on.stats.active_operations) / static_cast<double>(on.stats.evaluations));
  std::printf("  offspring with the parent's program (not run): %.1f%%\n",
              100.0 * static_cast<double>(on.evaluations - on.computed) / static_cast<double>(on.evaluations));
  std::printf("  operations found in the cache: %.1f%%\n",
              100.0 * static_cast<double>(on.stats.operations_reused) /
                  static_cast<double>(on.stats.operations_reused + on.stats.operations_computed));
  std::printf("  peak cache memory: %.1f MiB\n\n", static_cast<double>(on.peak_cache) / (1 << 20));

  // Where the time goes: the same lineage again, timing each function.
  const Measure prof = run_island(d.train, 0, seed, evaluations, true, cache_mb, true);
  std::vector<std::pair<double, std::size_t>> cost;
  double total = 0;
  for (std::size_t f = 0; f < prof.stats.function_seconds.size(); ++f) {
    cost.emplace_back(prof.stats.function_seconds[f], f);
    total += prof.stats.function_seconds[f];
  }
  std::sort(cost.rbegin(), cost.rend());
  std::printf("time in functions: %.2f s of %.2f s; the most expensive:\n", total, prof.seconds);
  for (std::size_t i = 0; i < 8 && i < cost.size(); ++i) {
    const auto [sec, f] = cost[i];
    std::printf("  %-16s %6.1f%%  %7llu image calls  %6.1f us each\n",
                std::string(function_info(static_cast<int>(f)).name).c_str(), 100 * sec / prof.seconds,
                static_cast<unsigned long long>(prof.stats.function_calls[f]),
                1e6 * sec / std::max<double>(1, static_cast<double>(prof.stats.function_calls[f])));
  }
  std::printf("\n");

  // The same island alone, then twice at once on two threads: the same work, so the ratio is the
  // parallel scaling of this machine alone, not a difference between two lineages.
  Measure pa, pb;
  double parallel_seconds = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    std::thread ta([&] { pa = run_island(d.train, 0, seed, evaluations, true, cache_mb); });
    std::thread tb([&] { pb = run_island(d.train, 0, seed, evaluations, true, cache_mb); });
    ta.join();
    tb.join();
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r == 0 || t < parallel_seconds) parallel_seconds = t;
  }
  const double single_rate = static_cast<double>(on.evaluations) / on.seconds;
  const double parallel_rate = static_cast<double>(pa.evaluations + pb.evaluations) / parallel_seconds;
  std::printf("1 island on one thread:               %8.1f evals/s (%.2f s)\n", single_rate, on.seconds);
  std::printf("2 islands on two threads:             %8.1f evals/s (%.2f s, fastest of %d)\n", parallel_rate,
              parallel_seconds, repeats);
  std::printf("  2-island/1-island throughput ratio: %.2f\n", parallel_rate / single_rate);
  std::printf("  per core: %.1f evals/s\n", parallel_rate / 2.0);

  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("\npeak resident memory of the process: %.1f MiB\n", static_cast<double>(usage.ru_maxrss) / 1024.0);
  return 0;
}
