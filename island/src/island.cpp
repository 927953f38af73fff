#include "cgpip/island/island.hpp"

#include <algorithm>

namespace cgpip {

Island::Island(std::string id, Evaluator& evaluator, Coordinator& coordinator, Rng rng, IslandSettings settings)
    : id_(std::move(id)),
      evaluator_(evaluator),
      coordinator_(coordinator),
      settings_(settings),
      strategy_(evaluator, rng, settings.strategy) {}

namespace {

// Besides the offspring: the first genome, each offer evaluated and each restart's random genome.
std::uint64_t evaluations_of(const StrategyCounters& c, const IslandReport& r) {
  return c.offspring + 1 + r.offers + r.restarts;
}

}  // namespace

// Returns true when the job is over.
bool Island::sync(IslandReport& report) {
  const std::uint64_t total = evaluations_of(strategy_.counters(), report);
  SyncRequest request{id_, strategy_.parent().genome, strategy_.parent().fitness(), total - synced_evaluations_};
  SyncReply reply = coordinator_.sync(request);
  if (reply.answered) synced_evaluations_ = total;
  if (reply.stop) return true;
  if (reply.better && reply.better_fitness >= given_up_) {
    ++report.declined;
  } else if (reply.better) {
    // Evaluated here again: the island keeps its own, consistent view of every individual's fitness.
    Individual offered = make_individual(std::move(*reply.better), evaluator_);
    ++report.offers;
    if (offered.fitness() <= strategy_.parent().fitness()) {
      if (offered.fitness() < strategy_.parent().fitness()) last_improvement_ = strategy_.counters().generations;
      strategy_.set_parent(std::move(offered));
      ++report.adoptions;
    }
  }
  // Only after an answered sync: the coordinator then holds the parent (its last improvement is older than this
  // sync), so the restart cannot lose the island's best.
  if (reply.answered) restart_if_stagnant(report);
  return false;
}

void Island::restart_if_stagnant(IslandReport& report) {
  const std::uint64_t generation = strategy_.counters().generations;
  if (!settings_.restart_after || generation - last_improvement_ < settings_.restart_after) return;
  given_up_ = std::min(given_up_, strategy_.parent().fitness());
  strategy_.set_parent(make_individual(random_genome(settings_.graph_length, evaluator_.plane_count(), strategy_.rng(),
                                                     settings_.strategy.mutation.endpoints),
                                       evaluator_));
  ++report.restarts;
  last_improvement_ = generation;
}

IslandReport Island::run(const std::atomic<bool>* cancel, const std::optional<Genome>& start) {
  return run([cancel] { return cancel && cancel->load(std::memory_order_relaxed); }, start);
}

IslandReport Island::run(const std::function<bool()>& cancelled, const std::optional<Genome>& start) {
  IslandReport report;
  Genome first = start ? *start
                       : random_genome(settings_.graph_length, evaluator_.plane_count(), strategy_.rng(),
                                       settings_.strategy.mutation.endpoints);
  strategy_.set_parent(make_individual(std::move(first), evaluator_));
  bool stop = sync(report);
  while (!stop && !cancelled()) {
    const bool improved = strategy_.step();
    const std::uint64_t generation = strategy_.counters().generations;
    if (improved) last_improvement_ = generation;
    if (settings_.max_generations && generation >= settings_.max_generations) break;
    if (generation % static_cast<std::uint64_t>(settings_.sync_interval) == 0) stop = sync(report);
  }
  report.generations = strategy_.counters().generations;
  report.evaluations = evaluations_of(strategy_.counters(), report);
  report.computed = strategy_.counters().computed;
  report.fitness = std::min(strategy_.parent().fitness(), given_up_);
  report.front = strategy_.front();
  return report;
}

}  // namespace cgpip
