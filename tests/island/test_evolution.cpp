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
