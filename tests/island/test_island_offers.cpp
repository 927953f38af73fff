#include <catch2/catch.hpp>

#include "cgpip/island/island.hpp"
#include "island/synthetic.hpp"

using namespace cgpip;
using namespace cgpip::test;

namespace {

// Two genomes of different fitness on `samples`; the first is the better (many random programs score MCC 0).
std::pair<Genome, Genome> better_and_worse(const std::vector<Sample>& samples, std::uint64_t seed) {
  Evaluator ev(samples, FitnessType::mcc);
  Rng rng(seed);
  Genome a = random_genome(20, 7, rng), b;
  double fa = ev.evaluate(decode(a)).fitness, fb = fa;
  while (fb == fa) {
    b = random_genome(20, 7, rng);
    fb = ev.evaluate(decode(b)).fitness;
  }
  if (fb < fa) std::swap(a, b);
  return {a, b};
}

// Offers `offer` at the first sync, whatever the island holds, and says stop at the second.
struct OfferOnce : Coordinator {
  explicit OfferOnce(Genome offer) : offer(std::move(offer)) {}
  SyncReply sync(const SyncRequest& request) override {
    evaluations += request.new_evaluations;
    SyncReply reply;
    if (syncs++ == 0)
      reply.better = offer;
    else
      reply.stop = true;
    return reply;
  }
  Genome offer;
  int syncs = 0;
  std::uint64_t evaluations = 0;
};

}  // namespace

TEST_CASE("an island counts the coordinator's offers, and adopts only those at least as fit here") {
  const auto samples = synthetic_samples(2, {24, 24}, 21);
  const auto [better, worse] = better_and_worse(samples, 22);
  auto run = [&](const Genome& start, const Genome& offer) {
    Evaluator ev(samples, FitnessType::mcc);
    OfferOnce coordinator(offer);
    IslandSettings settings;
    settings.graph_length = 20;
    Island island("i", ev, coordinator, Rng(23), settings);
    const IslandReport report = island.run(nullptr, start);
    // The offer was evaluated here, and counts: 10 generations of 4 offspring, the start and the offer.
    CHECK(report.evaluations == 40 + 1 + 1);
    CHECK(coordinator.evaluations == report.evaluations);
    return report;
  };
  const IslandReport refused = run(better, worse);  // a coordinator whose "better" is worse here
  CHECK(refused.offers == 1);
  CHECK(refused.adoptions == 0);
  const IslandReport taken = run(worse, better);
  CHECK(taken.offers == 1);
  CHECK(taken.adoptions == 1);
}

namespace {

// Answers no sync until the fourth (a server away), then counts what it is told, and stops the island at the
// sixth.
struct AwayThenBack : Coordinator {
  SyncReply sync(const SyncRequest& request) override {
    SyncReply reply;
    if (++syncs < 4) {
      reply.answered = false;
      return reply;
    }
    evaluations += request.new_evaluations;
    reply.stop = syncs == 6;
    return reply;
  }
  int syncs = 0;
  std::uint64_t evaluations = 0;
};

}  // namespace

TEST_CASE("an island claims the evaluations of unanswered syncs again, so work done while the server is away counts") {
  const auto samples = synthetic_samples(2, {24, 24}, 24);
  Evaluator ev(samples, FitnessType::mcc);
  AwayThenBack coordinator;
  IslandSettings settings;
  settings.graph_length = 20;
  Island island("i", ev, coordinator, Rng(25), settings);
  const IslandReport report = island.run(nullptr);
  CHECK(coordinator.syncs == 6);
  // Every evaluation counted once: before, the three unanswered syncs' evaluations were lost.
  CHECK(coordinator.evaluations == report.evaluations);
  CHECK(report.evaluations == 5 * 40 + 1);
}
