#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "../island/single_job.hpp"
#include "../island/synthetic.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/mutation.hpp"
#include "cgpip/server/job_coordinator.hpp"
#include "cgpip/server/verifier_pool.hpp"

using namespace cgpip;
using namespace cgpip::test;

TEST_CASE("the coordinator keeps the better individual and hands it to worse islands") {
  const auto train = synthetic_samples(2, {24, 24}, 1), val = synthetic_samples(2, {24, 24}, 2);
  JobCoordinator job(train, val, FitnessType::mcc, StopCriteria{0.0, 0, 0});
  Evaluator ev(train, FitnessType::mcc);
  Rng rng(3);
  // Two random genomes of different fitness (many random programs score MCC 0).
  Genome a = random_genome(20, 7, rng), b;
  double fa = ev.evaluate(decode(a)).fitness, fb = fa;
  while (fb == fa) {
    b = random_genome(20, 7, rng);
    fb = ev.evaluate(decode(b)).fitness;
  }
  if (fb < fa) std::swap(a, b), std::swap(fa, fb);  // a is the better one
  REQUIRE(fa < fb);

  SyncReply r1 = job.sync({"i1", a, fa, 40});
  CHECK_FALSE(r1.better);
  SyncReply r2 = job.sync({"i2", b, fb, 40});
  REQUIRE(r2.better);
  CHECK(*r2.better == a);
  CHECK(r2.better_fitness == fa);
  const JobSnapshot s = job.snapshot();
  CHECK(s.best == a);
  CHECK(s.evaluations == 80);
  CHECK(s.syncs == 2);
  CHECK(job.history().size() == 2);
}

TEST_CASE("a false fitness claim is rejected and counted, and the best does not change") {
  const auto train = synthetic_samples(2, {24, 24}, 4);
  JobCoordinator job(train, {}, FitnessType::mcc, StopCriteria{0.0, 0, 0});
  Evaluator ev(train, FitnessType::mcc);
  Rng rng(5);
  const Genome honest = random_genome(20, 7, rng);
  const double f = ev.evaluate(decode(honest)).fitness;
  job.sync({"good", honest, f, 1});
  const Genome liar = random_genome(20, 7, rng);
  const double true_f = ev.evaluate(decode(liar)).fitness;
  const double claim = std::max(0.0, std::min(f, true_f) - 0.1);
  job.sync({"liar", liar, claim, 1});
  const JobSnapshot s = job.snapshot();
  CHECK(s.rejected_claims == 1);
  CHECK(s.best == honest);
  CHECK(s.training.fitness == f);

  Genome broken = honest;
  broken.nodes[0].connections[0] = 0;
  job.sync({"broken", broken, 0.0, 1});
  CHECK(job.snapshot().rejected_claims == 2);
  CHECK(job.snapshot().best == honest);
}

TEST_CASE("an archipelago run stops at its budget, and its stored best never gets worse") {
  const auto train = synthetic_samples(3, {32, 24}, 6), val = synthetic_samples(2, {32, 24}, 7);
  JobCoordinator job(train, val, FitnessType::mcc, StopCriteria{-1.0, 2000, 0});  // an unreachable target
  std::vector<double> bests;
  std::mutex m;
  job.on_sync([&](const SyncRecord& r) {
    std::lock_guard lock(m);
    bests.push_back(r.best_fitness);
  });
  SingleJob a;
  a.islands = 2;
  a.graph_length = 30;
  const IslandPoolReport report = run_single_job(train, FitnessType::mcc, job, a);
  const JobSnapshot s = job.snapshot();
  CHECK(s.stopped);
  CHECK(s.stop_reason == "evaluation budget spent");
  CHECK(s.evaluations >= 2000);
  // Each island may finish the sync interval it is in: 10 generations of 4, plus one adoption.
  CHECK(s.evaluations <= 2000 + 2 * 41 + 2);
  CHECK(report.evaluations() == s.evaluations);
  // The callback runs outside the coordinator's lock, so its calls may come out of order; the
  // history is kept in sync order.
  const auto history = job.history();
  REQUIRE(history.size() > 10);
  CHECK(bests.size() == history.size());
  for (std::size_t i = 1; i < history.size(); ++i) REQUIRE(history[i].best_fitness <= history[i - 1].best_fitness);
  CHECK(s.validation.confusion.total() == 2u * 32 * 24);
}

TEST_CASE("one island with the same seed gives the same best genome; the target stops a run") {
  const auto train = synthetic_samples(2, {24, 24}, 8);
  auto run = [&](std::uint64_t seed, double target) {
    JobCoordinator job(train, {}, FitnessType::mcc, StopCriteria{target, 1200, 0});
    SingleJob a;
    a.islands = 1;
    a.seed = seed;
    a.graph_length = 30;
    run_single_job(train, FitnessType::mcc, job, a);
    return job.snapshot();
  };
  const JobSnapshot x = run(9, 0.0), y = run(9, 0.0);
  CHECK(genome_to_json(x.best).dump() == genome_to_json(y.best).dump());
  CHECK(x.evaluations == y.evaluations);
  const JobSnapshot easy = run(9, 0.9);
  CHECK(easy.stop_reason == "target fitness reached");
  CHECK(easy.training.fitness <= 0.9);
  CHECK(easy.evaluations < 1200);
}

TEST_CASE("with selection images, the job returns the best that scored best on them, not the last") {
  const auto train = synthetic_samples(3, {24, 24}, 21), select = synthetic_samples(2, {24, 24}, 22),
             val = synthetic_samples(2, {24, 24}, 23);
  JobCoordinator job(train, val, FitnessType::mcc, StopCriteria{0.0, 0, 0}, select);
  Evaluator on_train(train, FitnessType::mcc), on_select(select, FitnessType::mcc);
  Rng rng(24);
  // Genomes of strictly improving training fitness, as an evolution finds them.
  std::vector<std::pair<double, Genome>> found;
  for (int t = 0; t < 400 && found.size() < 12; ++t) {
    Genome g = random_genome(20, 7, rng);
    const double f = on_train.evaluate(decode(g)).fitness;
    if (std::none_of(found.begin(), found.end(), [&](const auto& p) { return p.first == f; }))
      found.emplace_back(f, std::move(g));
  }
  REQUIRE(found.size() >= 5);
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  double best_selection = 2.0;
  Genome expected;
  for (const auto& [fitness, genome] : found) {
    job.sync({"i", genome, fitness, 10});
    const Evaluation e = on_train.evaluate(decode(genome));
    const double s =
        held_out_scores_of(on_select.evaluate(decode(genome)), FitnessType::mcc, e.confusion.mcc() < 0).fitness;
    if (s <= best_selection) best_selection = s, expected = genome;
  }
  const JobSnapshot snap = job.snapshot();
  CHECK(snap.evolution_fitness == found.back().first);
  CHECK(snap.best == expected);
  CHECK(snap.selection.fitness == best_selection);
  // The islands still hear of the evolution's best.
  const SyncReply r = job.sync({"j", found.front().second, found.front().first, 10});
  REQUIRE(r.better);
  CHECK(*r.better == found.back().second);
}

TEST_CASE("new bests are validated at a rate set by the validation images' cost, and the job ends validated") {
  // 4 validation images for 2 training images: validating costs 2 evaluations, so at most every 400 (0.5%).
  const auto train = synthetic_samples(2, {24, 24}, 41), val = synthetic_samples(4, {24, 24}, 42);
  JobCoordinator job(train, val, FitnessType::mcc, StopCriteria{-1.0, 0, 0});
  Evaluator ev(train, FitnessType::mcc);
  Rng rng(43);
  // Successively fitter genomes from a hill climb, each claimed with 100 new evaluations.
  std::vector<std::pair<double, Genome>> found;
  const Genome first = random_genome(30, 7, rng);
  found.emplace_back(ev.evaluate(decode(first)).fitness, first);
  for (int t = 0; t < 5000 && found.size() < 12; ++t) {
    Genome child = mutate(found.back().second, rng);
    const double f = ev.evaluate(decode(child)).fitness;
    if (f < found.back().first) found.emplace_back(f, std::move(child));
  }
  REQUIRE(found.size() >= 6);
  std::uint64_t validated_at = 0;
  int validations = 0;
  // The last is held back, to be claimed after the job has stopped.
  for (std::size_t k = 0; k + 1 < found.size(); ++k) {
    job.sync({"i1", found[k].second, found[k].first, 100});
    const JobSnapshot s = job.snapshot();
    REQUIRE(s.best == found[k].second);
    REQUIRE(s.evaluations_at_best == 100 * (k + 1));
    if (k == 0 || s.evaluations_at_best >= validated_at + 400) {
      // Due: this best's own validation scores.
      REQUIRE(s.evaluations_at_validation == s.evaluations_at_best);
      REQUIRE(s.validation.mcc() == job.score_validation(s.best, s.inverted).mcc());
      validated_at = s.evaluations_at_best;
      ++validations;
    } else {
      REQUIRE(s.evaluations_at_validation == validated_at);
    }
  }
  CHECK(validations < static_cast<int>(found.size()));
  CHECK(validations >= 2);  // the first, and one due 400 evaluations later
  // Stopping validates what the job returns.
  job.cancel();
  REQUIRE(job.check_stop());
  const JobSnapshot end = job.snapshot();
  CHECK(end.evaluations_at_validation == end.evaluations_at_best);
  CHECK(end.validation.mcc() == job.score_validation(end.best, end.inverted).mcc());
  CHECK(end.validation.confusion.total() == 4u * 24 * 24);
  // Another island's claim that arrives after the stop is still adopted, and what the job returns is validated.
  CHECK(job.sync({"i2", found.back().second, found.back().first, 100}).stop);
  const JobSnapshot last = job.snapshot();
  REQUIRE(last.best == found.back().second);
  CHECK(last.evaluations_at_validation == last.evaluations_at_best);
  CHECK(last.validation.mcc() == job.score_validation(last.best, last.inverted).mcc());
}

TEST_CASE("claims from many threads at once: every accepted best is better than the one before, and the best wins") {
  const auto train = synthetic_samples(3, {48, 36}, 51);
  JobCoordinator job(train, {}, FitnessType::mcc, StopCriteria{-1.0, 0, 0});
  Evaluator ev(train, FitnessType::mcc);
  Rng rng(52);
  std::vector<std::pair<double, Genome>> claims;
  for (int t = 0; t < 64; ++t) {
    Genome g = random_genome(30, 7, rng);
    const double f = ev.evaluate(decode(g)).fitness;
    claims.emplace_back(f, std::move(g));
  }
  double best = 1;
  for (const auto& c : claims) best = std::min(best, c.first);
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      const std::string island = std::to_string(k);
      for (std::size_t i = static_cast<std::size_t>(k); i < claims.size(); i += 4)
        job.sync({island, claims[i].second, claims[i].first, 10});
    });
  for (std::thread& t : threads) t.join();
  const JobSnapshot s = job.snapshot();
  CHECK(s.training.fitness == best);
  CHECK(s.evaluations == 640);
  CHECK(s.syncs == 64);
  CHECK(s.rejected_claims == 0);
  double last = 2;
  std::uint64_t improved = 0;
  for (const SyncRecord& r : job.history()) {
    if (!r.improved) continue;
    ++improved;
    REQUIRE(r.best_fitness < last);
    last = r.best_fitness;
  }
  CHECK(improved == s.adoptions);
}

TEST_CASE("the verifier pool lends at most its limit at once, and makes evaluators only as they are needed") {
  const auto train = synthetic_samples(2, {16, 16}, 53);
  VerifierPool pool(train, FitnessType::mcc, EvaluatorOptions{}, 2);
  CHECK(pool.made() == 1);
  {
    // Held by pointer, so that the first can be given back while the others are out.
    std::unique_ptr<VerifierPool::Lease> a(new VerifierPool::Lease(pool.lease()));
    CHECK(pool.made() == 1);
    const VerifierPool::Lease b = pool.lease();
    CHECK(pool.made() == 2);
    CHECK(&**a != &*b);
    std::atomic<bool> third{false};
    std::thread waiter([&] {
      const VerifierPool::Lease c = pool.lease();
      third = true;
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    CHECK_FALSE(third.load());  // both are out: the third waits
    a.reset();
    waiter.join();
    CHECK(third.load());
  }
  CHECK(pool.made() == 2);
}
