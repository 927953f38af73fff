#include "cgpip/island/evolution_strategy.hpp"

#include <optional>

namespace cgpip {

namespace {

std::size_t size_of(const Individual& i) { return i.program.ops.size(); }

}  // namespace

EvolutionStrategy::EvolutionStrategy(Evaluator& evaluator, Rng rng, StrategySettings settings)
    : evaluator_(evaluator), rng_(rng), settings_(settings) {}

bool EvolutionStrategy::step() {
  std::optional<Individual> best;
  for (int k = 0; k < settings_.lambda; ++k) {
    Individual child;
    child.genome = mutate(parent_.genome, rng_, settings_.mutation);
    child.program = decode(child.genome);
    ++counters_.offspring;
    if (child.program == parent_.program) {
      // Same program as the parent: same fitness, nothing to compute.
      child.evaluation = parent_.evaluation;
    } else {
      child.evaluation = evaluator_.evaluate(child.program);
      ++counters_.computed;
    }
    // The first of equally fit (and, with parsimony, equally large) offspring wins, so the run depends on the
    // seed alone.
    if (!best || child.fitness() < best->fitness() ||
        (settings_.parsimony && child.fitness() == best->fitness() && size_of(child) < size_of(*best)))
      best = std::move(child);
  }
  ++counters_.generations;
  const bool improved = best->fitness() < parent_.fitness();
  const bool replaces = improved || (best->fitness() == parent_.fitness() &&
                                     (!settings_.parsimony || size_of(*best) <= size_of(parent_)));
  if (replaces) parent_ = std::move(*best);
  if (improved) ++counters_.improvements;
  return improved;
}

}  // namespace cgpip
