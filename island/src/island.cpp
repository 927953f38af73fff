#include "cgpip/island/island.hpp"

namespace cgpip {

Island::Island(std::string id, Evaluator& evaluator, Coordinator& coordinator, Rng rng, IslandSettings settings)
    : id_(std::move(id)),
      evaluator_(evaluator),
      coordinator_(coordinator),
      settings_(settings),
      strategy_(evaluator, rng, settings.strategy) {}

namespace {

std::uint64_t evaluations_of(const StrategyCounters& c, std::uint64_t extra) { return c.offspring + extra; }

}  // namespace

// Returns true when the job is over.
bool Island::sync(IslandReport& report) {
  const std::uint64_t total = evaluations_of(strategy_.counters(), report.offers + 1);
  SyncRequest request{id_, strategy_.parent().genome, strategy_.parent().fitness(), total - synced_evaluations_};
  SyncReply reply = coordinator_.sync(request);
  if (reply.answered) synced_evaluations_ = total;
  if (reply.stop) return true;
  if (reply.better) {
    // Evaluated here again: the island keeps its own, consistent view of every individual's fitness.
    Individual offered = make_individual(std::move(*reply.better), evaluator_);
    ++report.offers;
    if (offered.fitness() <= strategy_.parent().fitness()) {
      strategy_.set_parent(std::move(offered));
      ++report.adoptions;
    }
  }
  return false;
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
    strategy_.step();
    const std::uint64_t generation = strategy_.counters().generations;
    if (settings_.max_generations && generation >= settings_.max_generations) break;
    if (generation % static_cast<std::uint64_t>(settings_.sync_interval) == 0) stop = sync(report);
  }
  report.generations = strategy_.counters().generations;
  report.evaluations = evaluations_of(strategy_.counters(), report.offers + 1);
  report.computed = strategy_.counters().computed;
  report.fitness = strategy_.parent().fitness();
  report.front = strategy_.front();
  return report;
}

}  // namespace cgpip
