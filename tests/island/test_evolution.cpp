#include <catch2/catch.hpp>

#include <optional>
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

namespace {

// A mask that programs approach step by step: smoothed, of two planes, so each added operation can gain a little.
std::vector<Sample> graded_samples(int count, cv::Size size, std::uint64_t seed) {
  std::vector<Sample> samples = synthetic_samples(count, size, seed);
  for (Sample& s : samples) {
    cv::Mat sum = s.planes[2] + s.planes[5], smooth;
    cv::GaussianBlur(sum, smooth, {7, 7}, 0);
    s.target = smooth > 170;
  }
  return samples;
}

}  // namespace

TEST_CASE("with a parsimony price, each generation takes the offspring that an independent reading of the rule takes") {
  // The rule, read from evolution_strategy.hpp: an offspring may replace the parent when it is no less fit and no
  // higher in fitness + price * operations; of those the lowest priced wins, then the fitter, then the first.
  const auto samples = graded_samples(3, {32, 24}, 11);
  constexpr double kPrice = 0.01;
  Evaluator ev(samples, FitnessType::mcc), exact(samples, FitnessType::mcc, EvaluatorOptions{.cache = false});
  StrategySettings s;
  s.parsimony = true;
  s.parsimony_price = kPrice;
  const auto priced = [](double fitness, std::size_t ops) { return fitness + kPrice * static_cast<double>(ops); };
  std::size_t growths = 0, unpaid = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    EvolutionStrategy es(ev, Rng(seed), s);
    Rng init(seed + 100);
    es.set_parent(make_individual(random_genome(50, 7, init), ev));
    for (int g = 0; g < 250; ++g) {
      const Individual parent = es.parent();
      const double parent_priced = priced(parent.fitness(), parent.program.ops.size());
      Rng draws = es.rng();
      std::optional<Individual> chosen;
      double chosen_priced = 0;
      for (int k = 0; k < s.lambda; ++k) {
        Individual child;
        child.genome = mutate(parent.genome, draws, s.mutation);
        child.program = decode(child.genome);
        child.evaluation = exact.evaluate(child.program);
        const double p = priced(child.fitness(), child.program.ops.size());
        if (child.fitness() < parent.fitness() && p > parent_priced) ++unpaid;
        if (child.fitness() > parent.fitness() || p > parent_priced) continue;
        if (!chosen || p < chosen_priced || (p == chosen_priced && child.fitness() < chosen->fitness()))
          chosen = child, chosen_priced = p;
      }
      es.step();
      const Genome expected = chosen ? chosen->genome : parent.genome;
      REQUIRE(es.parent().genome == expected);
      REQUIRE(es.parent().fitness() <= parent.fitness());
      if (es.parent().program.ops.size() > parent.program.ops.size()) ++growths;
    }
  }
  // Both sides of the price happen: growth that paid for itself, and fitter offspring turned down as too large.
  CHECK(growths > 0);
  CHECK(unpaid > 0);
}

TEST_CASE(
    "early rejection and the program memo change no choice of the search: the same lineage, generation by generation") {
  const auto samples = synthetic_samples(6, {32, 24}, 12);
  for (const double parsimony : {-1.0, 0.0, 0.003}) {  // off; on; on at a price an operation
    INFO("parsimony " << parsimony);
    // Each of the two alone and both together, against neither.
    Evaluator both(samples, FitnessType::mcc), recalls(samples, FitnessType::mcc),
        rejects(samples, FitnessType::mcc, EvaluatorOptions{.memo_entries = 0}),
        neither(samples, FitnessType::mcc, EvaluatorOptions{.memo_entries = 0});
    StrategySettings on, off;
    on.parsimony = off.parsimony = parsimony >= 0;
    on.parsimony_price = off.parsimony_price = parsimony > 0 ? parsimony : 0;
    off.early_rejection = false;
    EvolutionStrategy a(both, Rng(31), on), b(neither, Rng(31), off), c(recalls, Rng(31), off), d(rejects, Rng(31), on);
    Rng init(32);
    const Genome first = random_genome(50, 7, init);
    a.set_parent(make_individual(first, both));
    b.set_parent(make_individual(first, neither));
    c.set_parent(make_individual(first, recalls));
    d.set_parent(make_individual(first, rejects));
    for (int g = 0; g < 500; ++g) {
      const bool improved = b.step();
      REQUIRE(a.step() == improved);
      REQUIRE(c.step() == improved);
      REQUIRE(d.step() == improved);
      for (const EvolutionStrategy* s : {&a, &c, &d}) {
        REQUIRE(s->parent().genome == b.parent().genome);
        REQUIRE(s->parent().fitness() == b.parent().fitness());
        REQUIRE_FALSE(s->parent().evaluation.rejected);
      }
    }
    CHECK(a.counters().improvements > 0);
    CHECK(both.stats().rejected > 0);
    CHECK(both.stats().recalled > 0);
    CHECK(recalls.stats().recalled > 0);
    CHECK(rejects.stats().recalled == 0);
    CHECK(neither.stats().rejected == 0);
    CHECK(neither.stats().recalled == 0);
    CHECK(both.stats().operations_computed < rejects.stats().operations_computed);
    CHECK(recalls.stats().operations_computed < neither.stats().operations_computed);
  }
}
