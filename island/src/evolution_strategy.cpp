#include "cgpip/island/evolution_strategy.hpp"

#include <algorithm>
#include <optional>

#include "cgpip/genome/program_cost.hpp"

namespace cgpip {

EvolutionStrategy::EvolutionStrategy(Evaluator& evaluator, Rng rng, StrategySettings settings)
    : evaluator_(evaluator), rng_(rng), settings_(settings) {}

void EvolutionStrategy::set_parent(Individual parent) {
  parent_ = std::move(parent);
  if (settings_.time_objective) front_.offer(parent_, estimated_program_ms(parent_.program));
}

bool EvolutionStrategy::step() {
  if (settings_.parsimony && settings_.parsimony_price > 0 && !settings_.time_objective) return step_priced();
  // What decides between equally fit programs: the estimated time with the time objective, else the size.
  const bool tie_break = settings_.parsimony || settings_.time_objective;
  const auto size_of = [&](const Individual& i) {
    return settings_.time_objective ? estimated_program_ms(i.program) : static_cast<double>(i.program.ops.size());
  };
  std::optional<Individual> best;
  for (int k = 0; k < settings_.lambda; ++k) {
    // An offspring matters only if it is at least as fit as the parent and every earlier offspring (ties can win
    // by size), so a rejected one, whose recorded fitness is a bound above that bar, loses every comparison that
    // its exact fitness would have lost: the generation ends as it would without rejection.
    Individual child = offspring([&](const Phenotype&) {
      if (settings_.time_objective) return kNoBar;
      return best && best->fitness() < parent_.fitness() ? best->fitness() : parent_.fitness();
    });
    // The first of equally fit (and, with parsimony, equally large) offspring wins, so the run depends on the
    // seed alone.
    if (!best || child.fitness() < best->fitness() ||
        (tie_break && child.fitness() == best->fitness() && size_of(child) < size_of(*best)))
      best = std::move(child);
  }
  ++counters_.generations;
  const bool improved = best->fitness() < parent_.fitness();
  const bool replaces =
      improved || (best->fitness() == parent_.fitness() && (!tie_break || size_of(*best) <= size_of(parent_)));
  if (replaces) parent_ = std::move(*best);
  if (improved) ++counters_.improvements;
  return improved;
}

Individual EvolutionStrategy::offspring(const std::function<double(const Phenotype&)>& bar_of) {
  Individual child;
  child.genome = mutate(parent_.genome, rng_, settings_.mutation);
  child.program = decode(child.genome);
  ++counters_.offspring;
  if (child.program == parent_.program) {
    // Same program as the parent: same fitness, nothing to compute.
    child.evaluation = parent_.evaluation;
    return child;
  }
  child.evaluation = evaluator_.evaluate(child.program, settings_.early_rejection ? bar_of(child.program) : kNoBar);
  ++counters_.computed;
  if (settings_.time_objective) front_.offer(child, estimated_program_ms(child.program));
  return child;
}

double EvolutionStrategy::priced(const Individual& i) const {
  return i.fitness() + settings_.parsimony_price * static_cast<double>(i.program.ops.size());
}

// An offspring may replace the parent when it is no less fit and no higher in priced fitness; of those, the lowest
// priced wins, then the fitter, then the first. An offspring of the parent's fitness and size may replace it, so the
// genotype still drifts where the program's worth does not change.
bool EvolutionStrategy::step_priced() {
  const double price = settings_.parsimony_price;
  const double parent_priced = priced(parent_);
  std::optional<Individual> best;
  double best_priced = parent_priced;
  for (int k = 0; k < settings_.lambda; ++k) {
    // The child matters only if its fitness is at most the parent's and at most the lowest priced fitness so far
    // less its own operations' price, which its size tells before it runs; past both, a bound decides as in step().
    Individual child = offspring([&](const Phenotype& program) {
      return std::min(parent_.fitness(), best_priced - price * static_cast<double>(program.ops.size()));
    });
    const double p = priced(child);
    const bool acceptable = child.fitness() <= parent_.fitness() && p <= parent_priced;
    if (acceptable && (!best || p < best_priced || (p == best_priced && child.fitness() < best->fitness()))) {
      best_priced = p;
      best = std::move(child);
    }
  }
  ++counters_.generations;
  if (!best) return false;
  const bool improved = best->fitness() < parent_.fitness();
  parent_ = std::move(*best);
  if (improved) ++counters_.improvements;
  return improved;
}

}  // namespace cgpip
