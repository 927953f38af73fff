#pragma once
// Genomes for the export tests: one small genome per image function, random genomes, and short evolved
// runs, so that together they use every function of the table.

#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "cgpip/functions/function_set.hpp"
#include "cgpip/genome/genome.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "cgpip/island/island.hpp"

namespace cgpip::test {

inline bool is_image_function(int f) {
  const FunctionInfo& info = function_info(f);
  return !info.is_nop && info.input_move == InputMove::none;
}

// NodeParams uniform over the gene ranges.
inline NodeParams random_params(Rng& rng) {
  NodeParams p;
  p.p0 = rng.uniform_real(-255.0, 255.0);
  p.p1 = rng.uniform_int(-16, 16);
  p.p2 = rng.uniform_int(-16, 16);
  p.frequency = rng.uniform_int(0, 16);
  p.orientation = rng.uniform_int(-8, 8);
  return p;
}

// Three nodes: SKIP to plane s, SKIP one further, then `function` reading those two planes, with random
// genes. The program is `function` alone, on real input planes.
inline Genome single_function_genome(int function, int plane, Rng& rng, double threshold) {
  Genome g;
  g.input_count = 7;
  g.threshold = threshold;
  const int skip = *find_function("SKIP");
  Node a;
  a.function = skip;
  a.params.p0 = plane;
  Node b;
  b.function = skip;
  b.params.p0 = 1;
  Node c;
  c.function = function;
  c.connections = {2, 1};
  c.params = random_params(rng);
  // A threshold-like P0 far outside the images' range gives a constant image; keep half of them in 0..255.
  if (rng.uniform_int(0, 1) == 0) c.params.p0 = rng.uniform_real(0.0, 255.0);
  g.nodes = {a, b, c};
  return g;
}

// Lets an island run a fixed budget, taking nothing from outside: a short evolution for tests.
class BudgetCoordinator : public Coordinator {
 public:
  explicit BudgetCoordinator(std::uint64_t budget) : budget_(budget) {}
  SyncReply sync(const SyncRequest& r) override {
    std::lock_guard lock(mutex_);
    used_ += r.new_evaluations;
    SyncReply reply;
    reply.stop = used_ >= budget_;
    return reply;
  }

 private:
  std::uint64_t budget_, used_ = 0;
  std::mutex mutex_;
};

inline Genome evolve(std::span<const Sample> training, std::uint64_t seed, std::uint64_t budget) {
  Evaluator evaluator(training, FitnessType::mcc);
  BudgetCoordinator coordinator(budget);
  Island island("test", evaluator, coordinator, Rng(seed), IslandSettings{});
  island.run();
  return island.best().genome;
}

inline std::set<int> functions_used(const Phenotype& p) {
  std::set<int> used;
  for (const Operation& op : p.ops) used.insert(op.function);
  return used;
}

}  // namespace cgpip::test
