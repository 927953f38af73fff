#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

#include "cgpip/genome/program_cost.hpp"
#include "cgpip/island/evolution_strategy.hpp"
#include "cgpip/island/pareto_front.hpp"
#include "island/synthetic.hpp"

using namespace cgpip;
using namespace cgpip::test;

namespace {

FrontPoint point(double fitness, double ms, int tag = 0) {
  FrontPoint p;
  p.fitness = fitness;
  p.estimated_ms = ms;
  p.operations = tag;
  return p;
}

bool dominates(const FrontPoint& a, const FrontPoint& b) {
  return a.fitness <= b.fitness && a.estimated_ms <= b.estimated_ms &&
         (a.fitness < b.fitness || a.estimated_ms < b.estimated_ms);
}

// The non-dominated set by brute force, as the reference: a point stays unless another beats or equals it
// in both (of equal points, the first offered).
std::vector<std::pair<double, double>> reference_front(const std::vector<FrontPoint>& offered) {
  std::vector<std::pair<double, double>> out;
  for (std::size_t i = 0; i < offered.size(); ++i) {
    bool beaten = false;
    for (std::size_t j = 0; j < offered.size() && !beaten; ++j) {
      if (i == j) continue;
      const bool equal = offered[j].fitness == offered[i].fitness && offered[j].estimated_ms == offered[i].estimated_ms;
      beaten = dominates(offered[j], offered[i]) || (equal && j < i);
    }
    if (!beaten) out.emplace_back(offered[i].estimated_ms, offered[i].fitness);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("the front keeps exactly the non-dominated points, fastest first") {
  Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    ParetoFront front(1000);
    std::vector<FrontPoint> offered;
    for (int i = 0; i < 200; ++i) {
      // Coarse values, so that ties in one objective and equal points both happen.
      offered.push_back(point(rng.uniform_int(0, 39) / 40.0, rng.uniform_int(0, 29) * 0.1, i));
      front.offer(offered.back());
    }
    std::vector<std::pair<double, double>> kept;
    for (const FrontPoint& p : front.points()) kept.emplace_back(p.estimated_ms, p.fitness);
    CHECK(kept == reference_front(offered));
    for (std::size_t i = 1; i < front.points().size(); ++i) {
      CHECK(front.points()[i - 1].estimated_ms < front.points()[i].estimated_ms);
      CHECK(front.points()[i - 1].fitness > front.points()[i].fitness);
    }
  }
}

TEST_CASE("a full front drops crowded interior points and keeps both ends") {
  ParetoFront front(5);
  // 20 points on a line of trade-offs: each faster one is less fit.
  for (int i = 0; i < 20; ++i) front.offer(point(i / 20.0, 20.0 - i));
  REQUIRE(front.points().size() == 5);
  CHECK(front.points().front().estimated_ms == 1.0);  // the fastest
  CHECK(front.points().back().fitness == 0.0);        // the fittest
  // Spread out: no two kept points are neighbours on the line.
  for (std::size_t i = 1; i < front.points().size(); ++i)
    CHECK(front.points()[i].estimated_ms - front.points()[i - 1].estimated_ms > 1.5);
  CHECK_THROWS(ParetoFront(1));
}

TEST_CASE("merging fronts gives the front of all their points") {
  Rng rng(3);
  ParetoFront a(1000), b(1000), all(1000);
  for (int i = 0; i < 100; ++i) {
    const FrontPoint p = point(rng.uniform01(), rng.uniform01());
    (i % 2 ? a : b).offer(p);
    all.offer(p);
  }
  a.merge(b);
  REQUIRE(a.points().size() == all.points().size());
  for (std::size_t i = 0; i < a.points().size(); ++i) {
    CHECK(a.points()[i].fitness == all.points()[i].fitness);
    CHECK(a.points()[i].estimated_ms == all.points()[i].estimated_ms);
  }
}

TEST_CASE("with the time objective the strategy archives a front, the same for the same seed") {
  const auto samples = synthetic_samples(3, {32, 24}, 11);
  auto run = [&](std::uint64_t seed, bool objective) {
    Evaluator ev(samples, FitnessType::mcc);
    StrategySettings s;
    s.time_objective = objective;
    EvolutionStrategy es(ev, Rng(seed), s);
    Rng init(seed + 100);
    es.set_parent(make_individual(random_genome(50, 7, init), ev));
    for (int g = 0; g < 300; ++g) es.step();
    return std::make_pair(es.front(), es.parent());
  };
  const auto [front, parent] = run(5, true);
  REQUIRE(front.points().size() >= 2);
  // The parent is the fittest program seen, so the fit end of the front is as fit as it.
  CHECK(front.points().back().fitness == parent.fitness());
  for (const FrontPoint& p : front.points()) CHECK(p.estimated_ms == Approx(estimated_program_ms(decode(p.genome))));
  const auto [again, again_parent] = run(5, true);
  REQUIRE(again.points().size() == front.points().size());
  for (std::size_t i = 0; i < front.points().size(); ++i) CHECK(again.points()[i].genome == front.points()[i].genome);
  CHECK(again_parent.genome == parent.genome);
  CHECK(run(5, false).first.points().empty());
}
