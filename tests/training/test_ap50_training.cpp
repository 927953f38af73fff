// The AP50 fitness through a whole run: the islands and the server that checks their claims agree on it.

#include <catch2/catch.hpp>

#include <atomic>

#include "cgpip/island/evaluator.hpp"
#include "cgpip/training/run_training.hpp"
#include "island/synthetic.hpp"

using namespace cgpip;

TEST_CASE("a run with the AP50 fitness is verified by its coordinator, and returns its best by AP50") {
  Dataset d;
  d.name = "discs";
  d.train = test::disc_samples(3, 51);
  d.validation = test::disc_samples(2, 52);
  TrainSettings s;
  s.islands = 2;
  s.stop.max_evaluations = 2000;
  s.progress = false;
  s.search = SearchSettings::generalising();
  s.search.aggregate = MccAggregate::ap50;
  const std::atomic<bool> stop{false};
  const TrainResult r = run_training(d, s, stop);
  CHECK(r.best.rejected_claims == 0);  // every claim the islands made, the server measured the same
  Evaluator ap50(d.train, FitnessType::mcc, EvaluatorOptions{.cache = false, .aggregate = MccAggregate::ap50});
  const double fitness = ap50.evaluate(decode(r.best.best)).fitness;
  CHECK(r.best.training.fitness == fitness);
  CHECK(fitness < 0.5);  // it found most of the discs
  // The report's pixel scores stay the pooled MCC.
  Evaluator pixel(d.train, FitnessType::mcc, EvaluatorOptions{.cache = false});
  CHECK(r.best.training.confusion.mcc() == Approx(std::abs(pixel.evaluate(decode(r.best.best)).confusion.mcc())));
}
