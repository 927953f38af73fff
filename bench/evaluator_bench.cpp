// Evaluation throughput on the engine's reference workload: the first 10 images by name of
// ../shared/datasets/weizmann_horse at 320x240, graph length 50, MCC fitness, a fixed seed and a fixed number of
// evaluations. Every configuration runs one island on one thread from the same seed, in a forked child of its
// own, so that each starts from a fresh heap, sets its own allocator and reports its own peak memory. The
// configurations run in turn, `--repeats` rounds, and each keeps its fastest run: the machine is shared and noisy.
//
// "before" is the evaluator as it was: every operation cached (512 MiB), no early rejection, glibc's default
// allocator. "after" is the default now: early rejection, only costly operations cached (128 MiB), the programs
// evaluated lately recalled (program_memo.hpp), freed image memory kept (image_memory.hpp). The rows between take
// one change away at a time. Every configuration must follow the same lineage (same best fitness): caching,
// recalling and rejection change no choice of the search.
//
// Then: the same island alone, against two copies of it on two threads at once (the parallel scaling of this
// machine), and where the time of "after" goes by function.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/functions/function_set.hpp"
#include "cgpip/island/island.hpp"
#include "cgpip/training/run_training.hpp"
#include "island_runs.hpp"

using namespace cgpip;

namespace {

struct Config {
  const char* name;
  bool rejection = true;
  bool cache = true;
  double cache_min_us = EvaluatorOptions{}.cache_min_us;
  std::size_t cache_mb = EvaluatorOptions{}.cache_bytes >> 20;
  bool keep_memory = true;
  std::size_t memo_entries = EvaluatorOptions{}.memo_entries;
  int islands = 1;  // islands on as many threads, each the same lineage
};

// Plain data, so that a child can hand it to its parent through a pipe.
struct Measure {
  double seconds = 0;      // wall time
  double cpu_seconds = 0;  // user + system time of the process: what the evaluation cost, less what others took
  std::uint64_t evaluations = 0, computed = 0, programs = 0, ops_computed = 0, ops_reused = 0, rejected = 0,
                images_skipped = 0, active_ops = 0, recalled = 0;
  std::size_t peak_cache = 0;
  double peak_rss_mib = 0;
  double fitness = 1;
  double function_seconds = 0;
  double verify_seconds = 0, validate_seconds = 0;  // through run_training: the coordinator's share
  std::uint64_t syncs = 0, improvements = 0;
  double top_seconds[8] = {};
  std::uint64_t top_calls[8] = {};
  int top_function[8] = {};
};

Measure run_islands(std::span<const Sample> train, const Config& c, std::uint64_t seed, std::uint64_t budget,
                    bool profile) {
  std::vector<Measure> each(static_cast<std::size_t>(c.islands));
  std::vector<EvaluatorStats> stats(each.size());
  const auto run_one = [&](std::size_t k) {
    bench::BudgetCoordinator coordinator(budget);
    Evaluator evaluator(train, FitnessType::mcc,
                        EvaluatorOptions{.cache = c.cache,
                                         .cache_bytes = c.cache_mb << 20,
                                         .cache_min_us = c.cache_min_us,
                                         .profile = profile,
                                         .memo_entries = c.memo_entries});
    IslandSettings settings;
    settings.strategy.early_rejection = c.rejection;
    Island island("island-" + std::to_string(k), evaluator, coordinator, Rng::derive(seed, 0), settings);
    const IslandReport r = island.run();
    Measure& m = each[k];
    m.evaluations = r.evaluations;
    m.computed = r.computed;
    m.fitness = r.fitness;
    m.peak_cache = evaluator.cache().peak_bytes();
    stats[k] = evaluator.stats();
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> threads;
  for (std::size_t k = 1; k < each.size(); ++k) threads.emplace_back(run_one, k);
  run_one(0);
  for (std::thread& t : threads) t.join();
  Measure m = each[0];
  m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (std::size_t k = 1; k < each.size(); ++k) {
    if (each[k].fitness != m.fitness) m.fitness = -1;  // threads disagree: flagged as a lineage mismatch
    m.evaluations += each[k].evaluations;
  }
  const EvaluatorStats& s = stats[0];
  m.programs = s.evaluations;
  m.ops_computed = s.operations_computed;
  m.ops_reused = s.operations_reused;
  m.rejected = s.rejected;
  m.images_skipped = s.images_skipped;
  m.recalled = s.recalled;
  m.active_ops = s.active_operations;
  if (profile) {
    std::vector<std::pair<double, int>> cost;
    for (std::size_t f = 0; f < s.function_seconds.size(); ++f) {
      cost.emplace_back(s.function_seconds[f], static_cast<int>(f));
      m.function_seconds += s.function_seconds[f];
    }
    std::sort(cost.rbegin(), cost.rend());
    for (int i = 0; i < 8 && i < static_cast<int>(cost.size()); ++i) {
      m.top_seconds[i] = cost[static_cast<std::size_t>(i)].first;
      m.top_function[i] = cost[static_cast<std::size_t>(i)].second;
      m.top_calls[i] = s.function_calls[static_cast<std::size_t>(cost[static_cast<std::size_t>(i)].second)];
    }
  }
  return m;
}

// The same lineage through run_training, which `cgpip train --islands 1` runs: the job coordinator in the
// process, which verifies every claimed improvement, validates bests at its rate and keeps the history.
Measure run_trained(const Dataset& d, std::uint64_t seed, std::uint64_t budget) {
  TrainSettings s;
  s.islands = 1;
  s.stop.max_evaluations = budget;
  s.seed = seed;
  s.search = SearchSettings::thesis();  // the bare island's search
  s.cache_mb = EvaluatorOptions{}.cache_bytes >> 20;
  s.progress = false;
  const std::atomic<bool> never{false};
  const auto t0 = std::chrono::steady_clock::now();
  const TrainResult r = run_training(d, s, never);
  Measure m;
  m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  m.evaluations = r.islands.evaluations();
  m.programs = r.islands.stats.evaluations;
  m.rejected = r.islands.stats.rejected;
  m.images_skipped = r.islands.stats.images_skipped;
  m.recalled = r.islands.stats.recalled;
  m.ops_computed = r.islands.stats.operations_computed;
  m.ops_reused = r.islands.stats.operations_reused;
  m.fitness = r.islands.runs.empty() ? 1.0 : r.islands.runs.front().fitness;
  m.verify_seconds = r.best.verification_seconds;
  m.validate_seconds = r.best.validation_seconds;
  m.syncs = r.best.syncs;
  m.improvements = r.bests.size();
  return m;
}

Measure measure(std::span<const Sample> train, const Config& c, std::uint64_t seed, std::uint64_t budget,
                bool profile = false) {
  return bench::in_child<Measure>(c.keep_memory, c.name, [&] { return run_islands(train, c, seed, budget, profile); });
}

double rate(const Measure& m) { return static_cast<double>(m.evaluations) / m.seconds; }
// Evaluations per CPU second of one thread: for one island the figure per core, less sensitive than the wall
// time to what else runs on a shared machine.
double cpu_rate(const Measure& m) { return static_cast<double>(m.evaluations) / m.cpu_seconds; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Evaluator throughput on the weizmann_horse workload: before and after, each change alone, 1 and 2 islands"};
  std::string dataset = std::string(CGPIP_SHARED_DIR) + "/datasets/weizmann_horse";
  std::uint64_t evaluations = 5000, seed = 2;
  int repeats = 3;
  app.add_option("--dataset", dataset, "Dataset folder")->capture_default_str();
  app.add_option("--evals", evaluations, "Evaluations per island and run")->capture_default_str();
  app.add_option("--seed", seed, "Seed")->capture_default_str();
  app.add_option("--repeats", repeats, "Rounds of every configuration, the fastest run of each kept")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  bool train_only = false;
  app.add_flag("--train-only", train_only, "Only compare run_training with the bare island");
  std::vector<std::string> only;
  app.add_option("--only", only,
                 "Run only these configurations beside \"before\" (the ratios' base), and only their table, e.g. "
                 "\"after (the default)\" \"after, no cache\"");
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(1);

  LoadOptions load;
  load.resize = cv::Size(320, 240);
  load.train_count = 10;
  const Dataset d = load_dataset(dataset, load);
  std::printf("workload: %s, %zu images at 320x240, %zu planes, graph length 50, MCC, seed %llu, %llu evaluations\n",
              dataset.c_str(), d.train.size(), d.plane_count(), static_cast<unsigned long long>(seed),
              static_cast<unsigned long long>(evaluations));
  std::printf("machine: %u hardware threads; %d rounds, fastest run of each configuration kept\n\n",
              std::thread::hardware_concurrency(), repeats);

  const Config after{.name = "after (the default)"};
  bool same = true;
  if (!train_only) {
    const Config before{.name = "before",
                        .rejection = false,
                        .cache_min_us = 0,
                        .cache_mb = 512,
                        .keep_memory = false,
                        .memo_entries = 0};
    std::vector<Config> configs = {
        before,
        {.name = "before + kept image memory",
         .rejection = false,
         .cache_min_us = 0,
         .cache_mb = 512,
         .memo_entries = 0},
        {.name = "after, glibc's allocator", .keep_memory = false},
        {.name = "after, no early rejection", .rejection = false},
        {.name = "after, no program memo", .memo_entries = 0},
        {.name = "after, no cache", .cache = false},
        {.name = "after, no cache and no memo", .cache = false, .memo_entries = 0},
        {.name = "after, every operation cached", .cache_min_us = 0},
        {.name = "after, 32 MiB cache", .cache_mb = 32},
        {.name = "after, 512 MiB cache", .cache_mb = 512},
        // Larger than all the costly operations' images of the run (its peak stays below the budget), so nothing
        // is evicted: its gain over "no cache" is the most that reusing costly results can pay on this workload.
        {.name = "after, 8 GiB cache", .cache_mb = 8192},
        after,
    };
    if (!only.empty()) {
      for (const std::string& name : only)
        if (std::none_of(configs.begin(), configs.end(), [&](const Config& c) { return name == c.name; })) {
          std::fprintf(stderr, "--only: no configuration \"%s\"; this bench has:", name.c_str());
          for (const Config& c : configs) std::fprintf(stderr, " \"%s\"", c.name);
          std::fprintf(stderr, "\n");
          return 2;
        }
      // "before" stays first: it is what the ratios are against.
      std::vector<Config> chosen = {before};
      for (std::size_t i = 1; i < configs.size(); ++i)
        if (std::find(only.begin(), only.end(), configs[i].name) != only.end()) chosen.push_back(configs[i]);
      configs = chosen;
    }
    std::vector<Measure> best(configs.size());
    for (int r = 0; r < repeats; ++r)
      for (std::size_t i = 0; i < configs.size(); ++i) {
        const Measure m = measure(d.train, configs[i], seed, evaluations);
        if (r == 0 || m.cpu_seconds < best[i].cpu_seconds) best[i] = m;
      }

    std::printf("%-32s %9s %7s %8s %8s %8s %9s %9s %9s %8s %9s %8s %8s\n", "configuration", "evals/s", "ratio", "cpu s",
                "wall s", "programs", "recalled", "rejected", "skipped", "ops run", "ops cached", "cache MiB",
                "peak MiB");
    for (std::size_t i = 0; i < configs.size(); ++i) {
      const Measure& m = best[i];
      same = same && m.fitness == best[0].fitness;
      const double images = static_cast<double>(m.programs - m.recalled) * static_cast<double>(d.train.size());
      std::printf("%-32s %9.1f %6.2fx %8.2f %8.2f %8llu %8.1f%% %8.1f%% %8.1f%% %8llu %9llu %8.1f %8.1f\n",
                  configs[i].name, cpu_rate(m), cpu_rate(m) / cpu_rate(best[0]), m.cpu_seconds, m.seconds,
                  static_cast<unsigned long long>(m.programs),
                  100.0 * static_cast<double>(m.recalled) / std::max(1.0, static_cast<double>(m.programs)),
                  100.0 * static_cast<double>(m.rejected) / std::max(1.0, static_cast<double>(m.programs)),
                  100.0 * static_cast<double>(m.images_skipped) / std::max(1.0, images),
                  static_cast<unsigned long long>(m.ops_computed), static_cast<unsigned long long>(m.ops_reused),
                  static_cast<double>(m.peak_cache) / (1 << 20), m.peak_rss_mib);
    }
    std::printf(
        "  programs: offspring whose program differed from the parent's; recalled: of those, found in the program\n"
        "  memo; rejected: stopped early; skipped: of the image evaluations of those not recalled, not run;\n"
        "  ops: one per operation per image\n");
    std::printf("  same lineage in every configuration: %s (best fitness %.6f)\n", same ? "yes" : "NO",
                best[0].fitness);
    const Measure& a = best.back();
    std::printf("  mean operations per program run: %.2f; offspring with the parent's program (not run): %.1f%%\n\n",
                static_cast<double>(a.active_ops) / std::max(1.0, static_cast<double>(a.programs)),
                100.0 * static_cast<double>(a.evaluations - a.computed) / static_cast<double>(a.evaluations));

    if (!only.empty()) return same ? 0 : 1;  // a chosen few: the table alone

    // Where the time of "after" goes.
    const Measure prof = measure(d.train, after, seed, evaluations, true);
    std::printf("time in functions (after): %.2f s of %.2f s; the most expensive:\n", prof.function_seconds,
                prof.seconds);
    for (int i = 0; i < 8; ++i)
      if (prof.top_calls[i] > 0)
        std::printf("  %-16s %6.1f%%  %7llu image calls  %6.1f us each\n",
                    std::string(function_info(prof.top_function[i]).name).c_str(),
                    100 * prof.top_seconds[i] / prof.seconds, static_cast<unsigned long long>(prof.top_calls[i]),
                    1e6 * prof.top_seconds[i] / static_cast<double>(prof.top_calls[i]));
    std::printf("\n");

    // The same island alone, then twice at once on two threads: the same work, so the ratio is the parallel
    // scaling of this machine alone, not a difference between two lineages.
    Config two = after;
    two.name = "after, 2 islands on 2 threads";
    two.islands = 2;
    Measure one_best, two_best;
    for (int r = 0; r < repeats; ++r) {
      const Measure o = measure(d.train, after, seed, evaluations);
      const Measure t = measure(d.train, two, seed, evaluations);
      if (r == 0 || o.seconds < one_best.seconds) one_best = o;
      if (r == 0 || t.seconds < two_best.seconds) two_best = t;
    }
    std::printf("1 island on one thread:               %8.1f evals/s (%.2f s)\n", rate(one_best), one_best.seconds);
    std::printf("2 islands on two threads:             %8.1f evals/s (%.2f s)%s\n", rate(two_best), two_best.seconds,
                two_best.fitness == one_best.fitness ? "" : "  LINEAGE MISMATCH");
    std::printf("  2-island/1-island throughput ratio: %.2f\n", rate(two_best) / rate(one_best));
    std::printf("  per core: %.1f evals/s of CPU time\n", cpu_rate(two_best));
  }

  // The island through run_training against the bare island, on the same lineage. The job also holds out
  // validation images as `cgpip train` does by default: half of the folder (20 of weizmann_horse's 40, twice the
  // training images), which the coordinator scores at its rate.
  LoadOptions with_validation = load;
  with_validation.validation_half = true;
  const Dataset v = load_dataset(dataset, with_validation);
  Measure bare_best, trained_best;
  for (int r = 0; r < repeats; ++r) {
    const Measure b = measure(v.train, after, seed, evaluations);
    const Measure t = bench::in_child<Measure>(true, "run_training", [&] { return run_trained(v, seed, evaluations); });
    if (r == 0 || b.seconds < bare_best.seconds) bare_best = b;
    if (r == 0 || t.seconds < trained_best.seconds) trained_best = t;
  }
  std::printf("\nbare island, %zu training images:        %8.1f evals/s (%.2f s wall, %.2f s CPU)\n", v.train.size(),
              rate(bare_best), bare_best.seconds, bare_best.cpu_seconds);
  std::printf("through run_training (%zu validation):   %8.1f evals/s (%.2f s wall, %.2f s CPU)%s\n",
              v.validation.size(), rate(trained_best), trained_best.seconds, trained_best.cpu_seconds,
              trained_best.fitness == bare_best.fitness ? "" : "  LINEAGE MISMATCH");
  std::printf("  run_training over the bare island: %.3f in wall time, %.3f in CPU time\n",
              trained_best.seconds / bare_best.seconds, trained_best.cpu_seconds / bare_best.cpu_seconds);
  std::printf("  of run_training's time: %.2f s verifying %llu improvements, %.2f s validating, over %llu syncs\n",
              trained_best.verify_seconds, static_cast<unsigned long long>(trained_best.improvements),
              trained_best.validate_seconds, static_cast<unsigned long long>(trained_best.syncs));
  return same ? 0 : 1;
}
