#pragma once
// The (1 + lambda) evolution strategy of CGP (CGP-IP.md "Search"): one parent, lambda offspring by mutation
// alone, and the best offspring replaces the parent when it is at least as fit. Accepting equal
// fitness lets the genotype drift through neutral changes.

#include <cstdint>
#include <functional>

#include "cgpip/genome/mutation.hpp"
#include "cgpip/genome/rng.hpp"
#include "cgpip/island/individual.hpp"
#include "cgpip/island/pareto_front.hpp"

namespace cgpip {

struct StrategySettings {
  int lambda = 4;
  MutationSettings mutation;
  // At equal fitness the program with fewer operations wins, and an equally fit offspring replaces the parent
  // only when it is no larger: drift stays neutral in fitness but cannot grow the program.
  bool parsimony = false;
  // With parsimony, the fitness each added operation must buy (0 = none: size only breaks ties). An offspring
  // replaces the parent only when it is no less fit and fitness + price * operations is no higher, so the parent
  // never loses fitness and grows only where the growth pays. Parsimony pressure of this form (a size term in
  // the selection) is the classic GP remedy for bloat; here it also bounds how far 5 to 20 images can pull the
  // program toward detail that they alone show.
  double parsimony_price = 0;
  // --objectives quality,time: every offspring is offered to a Pareto front of fitness against estimated time
  // (pareto_front.hpp), and at equal fitness the faster program wins, as the smaller does under parsimony.
  bool time_objective = false;
  // Each offspring is evaluated against the bar it must reach to matter (the better of the parent and the best
  // offspring so far) and stopped as soon as it provably cannot (evaluator.hpp): the same choices, fewer images.
  // Off with the time objective, whose front needs every offspring's exact fitness.
  bool early_rejection = true;
};

struct StrategyCounters {
  std::uint64_t generations = 0;
  std::uint64_t offspring = 0;  // every offspring has a fitness: these are the evaluations
  std::uint64_t computed = 0;   // offspring whose program differed from the parent's and ran
  std::uint64_t improvements = 0;
};

class EvolutionStrategy {
 public:
  EvolutionStrategy(Evaluator& evaluator, Rng rng, StrategySettings settings = {});

  void set_parent(Individual parent);
  const Individual& parent() const { return parent_; }
  // One generation; returns true when the parent's fitness improved.
  bool step();

  const StrategyCounters& counters() const { return counters_; }
  Rng& rng() { return rng_; }
  // Empty unless settings.time_objective.
  const ParetoFront& front() const { return front_; }

 private:
  Evaluator& evaluator_;
  Rng rng_;
  StrategySettings settings_;
  bool step_priced();
  // One offspring of the parent: mutated, decoded and evaluated against the bar it must reach (given its program),
  // or given the parent's evaluation when its program is the parent's.
  Individual offspring(const std::function<double(const Phenotype&)>& bar_of);
  double priced(const Individual& i) const;
  Individual parent_;
  StrategyCounters counters_;
  ParetoFront front_;
};

}  // namespace cgpip
