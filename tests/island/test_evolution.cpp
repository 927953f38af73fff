#include <catch2/catch.hpp>

#include "cgpip/island/evolution_strategy.hpp"
#include "island/synthetic.hpp"

using namespace cgpip;
using namespace cgpip::test;

TEST_CASE("the 1+4 strategy never loses fitness and drifts through neutral changes") {
  const auto samples = synthetic_samples(3, {32, 24}, 11);
  Evaluator ev(samples, FitnessType::mcc);
  Rng rng(12);
  EvolutionStrategy es(ev, Rng(13));
  es.set_parent(make_individual(random_genome(50, 7, rng), ev));
  const double start = es.parent().fitness();
  double previous = start;
  int drift = 0;
  for (int g = 0; g < 300; ++g) {
    const Genome before = es.parent().genome;
    es.step();
    REQUIRE(es.parent().fitness() <= previous);
    if (es.parent().fitness() == previous && !(es.parent().genome == before)) ++drift;
    previous = es.parent().fitness();
  }
  CHECK(es.counters().offspring == 1200);
  CHECK(es.counters().computed < es.counters().offspring);  // some offspring kept the parent's program
  CHECK(drift > 10);
  CHECK(es.parent().fitness() < start);
  CHECK(es.counters().improvements > 0);
}

TEST_CASE("the same seed gives the same lineage") {
  const auto samples = synthetic_samples(2, {24, 24}, 14);
  auto run = [&](std::uint64_t seed) {
    Evaluator ev(samples, FitnessType::mcc);
    EvolutionStrategy es(ev, Rng(seed));
    Rng init(seed + 1);
    es.set_parent(make_individual(random_genome(30, 7, init), ev));
    for (int g = 0; g < 100; ++g) es.step();
    return es.parent().genome;
  };
  CHECK(run(5) == run(5));
  CHECK_FALSE(run(5) == run(6));
}

TEST_CASE("with parsimony, neutral drift never grows the program, and programs end smaller") {
  const auto samples = synthetic_samples(3, {32, 24}, 11);
  auto run = [&](bool parsimony, std::uint64_t seed, std::size_t* max_growth) {
    Evaluator ev(samples, FitnessType::mcc);
    StrategySettings s;
    s.parsimony = parsimony;
    EvolutionStrategy es(ev, Rng(seed), s);
    Rng init(seed + 100);
    es.set_parent(make_individual(random_genome(50, 7, init), ev));
    for (int g = 0; g < 400; ++g) {
      const double fitness = es.parent().fitness();
      const std::size_t ops = es.parent().program.ops.size();
      es.step();
      if (es.parent().fitness() == fitness && es.parent().program.ops.size() > ops)
        *max_growth = std::max(*max_growth, es.parent().program.ops.size() - ops);
    }
    return es.parent();
  };
  std::size_t growth_with = 0, growth_without = 0, ops_with = 0, ops_without = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    ops_with += run(true, seed, &growth_with).program.ops.size();
    ops_without += run(false, seed, &growth_without).program.ops.size();
  }
  CHECK(growth_with == 0);
  CHECK(growth_without > 0);  // without it, drift does grow programs at equal fitness
  CHECK(ops_with < ops_without);
}

TEST_CASE("early rejection changes no choice of the search: the same lineage, generation by generation") {
  const auto samples = synthetic_samples(6, {32, 24}, 12);
  for (const bool parsimony : {false, true}) {
    Evaluator with(samples, FitnessType::mcc), without(samples, FitnessType::mcc);
    StrategySettings on, off;
    on.parsimony = off.parsimony = parsimony;
    off.early_rejection = false;
    EvolutionStrategy a(with, Rng(31), on), b(without, Rng(31), off);
    Rng init(32);
    const Genome first = random_genome(50, 7, init);
    a.set_parent(make_individual(first, with));
    b.set_parent(make_individual(first, without));
    for (int g = 0; g < 500; ++g) {
      REQUIRE(a.step() == b.step());
      REQUIRE(a.parent().genome == b.parent().genome);
      REQUIRE(a.parent().fitness() == b.parent().fitness());
      REQUIRE_FALSE(a.parent().evaluation.rejected);
    }
    CHECK(a.counters().improvements == b.counters().improvements);
    CHECK(a.counters().improvements > 0);
    CHECK(with.stats().rejected > 0);
    CHECK(without.stats().rejected == 0);
    CHECK(with.stats().operations_computed < without.stats().operations_computed);
  }
}
