#include <catch2/catch.hpp>

#include <array>

#include "../genome/genome_builder.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/genome/mutation.hpp"
#include "cgpip/island/evaluator.hpp"
#include "island/synthetic.hpp"

using namespace cgpip;
using namespace cgpip::test;

TEST_CASE("the evaluator's fitness equals the interpreter's output scored pixel by pixel") {
  const auto samples = synthetic_samples(3, {40, 30}, 1);
  Evaluator ev(samples, FitnessType::mcc);
  Rng rng(2);
  for (int t = 0; t < 40; ++t) {
    const Genome g = random_genome(20, 7, rng);
    const Phenotype p = decode(g);
    const Evaluation e = ev.evaluate(p);
    Confusion ref;
    for (const Sample& s : samples) ref += confusion(run_program(p, s.planes), s.target, p.threshold);
    REQUIRE(e.confusion.tp == ref.tp);
    REQUIRE(e.confusion.fp == ref.fp);
    REQUIRE(e.fitness == Approx(1.0 - std::abs(ref.mcc())));
  }
}

TEST_CASE("cached and uncached evaluation agree bit for bit along a lineage") {
  const auto samples = synthetic_samples(4, {32, 24}, 3);
  Evaluator cached(samples, FitnessType::mcc, {true, std::size_t{64} << 20});
  Evaluator plain(samples, FitnessType::mcc, {false, 0});
  Rng rng(4);
  Genome g = random_genome(50, 7, rng);
  for (int t = 0; t < 300; ++t) {
    const Phenotype p = decode(g);
    const Evaluation a = cached.evaluate(p), b = plain.evaluate(p);
    REQUIRE(a.fitness == b.fitness);
    REQUIRE(a.confusion.tp == b.confusion.tp);
    g = mutate(g, rng);
  }
  CHECK(cached.stats().operations_reused > 0);
  CHECK(plain.stats().operations_reused == 0);
  CHECK(cached.stats().operations_computed < plain.stats().operations_computed);
}

TEST_CASE("a changed output node recomputes that node alone; the rest comes from the cache") {
  const auto samples = synthetic_samples(2, {16, 16}, 5);
  EvaluatorOptions every;
  every.cache_min_us = 0;  // cache every operation, however cheap
  Evaluator ev(samples, FitnessType::mcc, every);
  const Genome g = genome({node("INP"), node("gauss", 1), node("sqrt", 1), node("add", 1, 2)});
  ev.evaluate(decode(g));
  REQUIRE(ev.stats().operations_computed == 3 * 2);  // one per operation per image
  Genome h = g;
  h.nodes[3].function = fn("max");
  ev.evaluate(decode(h));
  CHECK(ev.stats().operations_computed == 4 * 2);
  CHECK(ev.stats().operations_reused == 2 * 2);
  // Only the threshold changed: nothing to compute.
  Genome k = h;
  k.threshold = 3;
  ev.evaluate(decode(k));
  CHECK(ev.stats().operations_computed == 4 * 2);
}

TEST_CASE("by default only costly operations are cached") {
  const auto samples = synthetic_samples(2, {16, 16}, 5);
  Evaluator ev(samples, FitnessType::mcc);
  // canny costs milliseconds a call, max and sqrt tens of microseconds (function_costs.cpp).
  const Genome g = genome({node("INP"), node("canny", 1), node("sqrt", 1), node("max", 1, 2)});
  ev.evaluate(decode(g));
  Genome h = g;
  h.nodes[3].function = fn("min");
  ev.evaluate(decode(h));
  CHECK(ev.stats().operations_reused == 2);              // canny on each image
  CHECK(ev.stats().operations_computed == (3 + 2) * 2);  // sqrt again, and min
  CHECK(ev.cache().size() == 2);
}

TEST_CASE("a node used twice is computed once per evaluation, even without the cache") {
  const auto samples = synthetic_samples(2, {16, 16}, 6);
  Evaluator ev(samples, FitnessType::mcc, {false, 0});
  const Genome g = genome({node("INP"), node("gauss", 1), node("mul", 1, 1), node("add", 1, 2)});
  ev.evaluate(decode(g));
  CHECK(ev.stats().operations_computed == 3 * 2);
}

TEST_CASE("Type A fitness is the mean absolute 8-bit error") {
  auto samples = synthetic_samples(2, {20, 10}, 7);
  for (Sample& s : samples) s.target = s.planes[0] + 10.0f;  // the task: add 10 to plane 0
  Evaluator ev(samples, FitnessType::mae);
  const Genome exact = genome({node("INP"), node("addc", 1, 1, NodeParams{10, 0, 0, 0, 0})});
  CHECK(ev.evaluate(decode(exact)).fitness == Approx(0.0).margin(1e-9));
  const Genome off = genome({node("INP"), node("addc", 1, 1, NodeParams{13, 0, 0, 0, 0})});
  // Rounding both sides to 8 bit makes each pixel's error 3 (values stay below 255).
  CHECK(ev.evaluate(decode(off)).fitness == Approx(3.0).margin(0.02));
}

TEST_CASE("the evaluator refuses targets that do not fit") {
  auto samples = synthetic_samples(1, {8, 8}, 8);
  samples[0].target = cv::Mat(4, 4, CV_8UC1, cv::Scalar(0));
  CHECK_THROWS_WITH(Evaluator(samples, FitnessType::mcc), Catch::Contains("target of 0"));
  CHECK_THROWS(Evaluator(std::span<const Sample>{}, FitnessType::mcc));
}

TEST_CASE("with an Otsu or adaptive endpoint, the fitness is the interpreter's output masked by it") {
  const auto samples = synthetic_samples(3, {40, 30}, 5);
  Evaluator ev(samples, FitnessType::mcc);
  Rng rng(6);
  MutationSettings all;
  all.endpoints = EndpointKinds::all();
  int masked = 0;
  for (int t = 0; t < 60; ++t) {
    const Genome g = random_genome(20, 7, rng, all.endpoints);
    const Phenotype p = decode(g);
    const Evaluation e = ev.evaluate(p);
    Confusion ref;
    for (const Sample& s : samples)
      ref += confusion_of_masks(endpoint_mask(run_program(p, s.planes), g.endpoint, g.threshold, false), s.target);
    masked += g.endpoint.kind != EndpointKind::global_threshold;
    REQUIRE(e.confusion.tp == ref.tp);
    REQUIRE(e.confusion.fp == ref.fp);
    REQUIRE(e.confusion.fn == ref.fn);
    REQUIRE(e.fitness == Approx(1.0 - std::abs(ref.mcc())));
  }
  CHECK(masked > 20);
}

TEST_CASE("per-image fitness is 1 - |mean of each image's MCC| of the interpreter's masks, with pooled counts kept") {
  const auto samples = synthetic_samples(4, {40, 30}, 12);
  Evaluator ev(samples, FitnessType::mcc, EvaluatorOptions{.cache = false, .aggregate = MccAggregate::per_image});
  Evaluator pooled(samples, FitnessType::mcc, EvaluatorOptions{.cache = false});
  Rng rng(13);
  MutationSettings all;
  all.endpoints = EndpointKinds::all();
  int differ = 0;
  for (int t = 0; t < 60; ++t) {
    const Genome g = random_genome(20, 7, rng, all.endpoints);
    const Phenotype p = decode(g);
    const Evaluation e = ev.evaluate(p);
    Confusion sum;
    double mean = 0;
    for (const Sample& s : samples) {
      const Confusion c =
          confusion_of_masks(endpoint_mask(run_program(p, s.planes), g.endpoint, g.threshold, false), s.target);
      sum += c;
      mean += c.mcc() / static_cast<double>(samples.size());
    }
    REQUIRE(e.fitness == Approx(1.0 - std::abs(mean)).margin(1e-12));
    REQUIRE(e.confusion.tp == sum.tp);
    REQUIRE(e.confusion.fp == sum.fp);
    const Evaluation q = pooled.evaluate(p);
    REQUIRE(q.fitness == Approx(1.0 - std::abs(sum.mcc())).margin(1e-12));
    differ += std::abs(q.fitness - e.fitness) > 1e-3;
  }
  CHECK(differ > 10);  // 17 of 60 here: many random programs mark nothing, which both score 1
}

TEST_CASE("per-image fitness: an image where the object is missed costs its share, however small the object") {
  // Two images: a large object and a small one. Marking the large one alone scores well pooled, and only half
  // per image, since the second image's MCC is 0.
  std::vector<Sample> set(2);
  for (int i = 0; i < 2; ++i) {
    Sample& s = set[static_cast<std::size_t>(i)];
    s.name = "image" + std::to_string(i);
    cv::Mat plane(40, 40, CV_32FC1, cv::Scalar(0));
    s.target = cv::Mat::zeros(40, 40, CV_8UC1);
    const cv::Rect object = i == 0 ? cv::Rect(0, 0, 30, 30) : cv::Rect(36, 36, 3, 3);
    s.target(object).setTo(255);
    if (i == 0) plane(object).setTo(200);  // the small object looks like background
    s.planes.assign(7, plane);
  }
  const Phenotype p = decode(test::genome({test::node("INP")}, 100.0));  // plane 0 > 100
  Evaluator pooled(set, FitnessType::mcc, EvaluatorOptions{.cache = false});
  Evaluator per_image(set, FitnessType::mcc, EvaluatorOptions{.cache = false, .aggregate = MccAggregate::per_image});
  const double pooled_fitness = pooled.evaluate(p).fitness, per_image_fitness = per_image.evaluate(p).fitness;
  CHECK(pooled_fitness < 0.01);
  CHECK(per_image_fitness == Approx(0.5).margin(1e-12));
}

TEST_CASE("early rejection: a program that can reach the bar is evaluated in full, one that cannot is stopped") {
  const auto samples = synthetic_samples(8, {24, 18}, 9);
  for (const auto& [type, aggregate] :
       {std::pair{FitnessType::mcc, MccAggregate::pooled}, std::pair{FitnessType::mcc, MccAggregate::per_image},
        std::pair{FitnessType::mae, MccAggregate::pooled}}) {
    auto set = samples;
    if (type == FitnessType::mae)
      for (Sample& s : set) s.target = s.planes[1] * 0.5f + 20.0f;
    Evaluator exact(set, type, EvaluatorOptions{.cache = false, .cache_bytes = 0, .aggregate = aggregate});
    Evaluator bounded(set, type, EvaluatorOptions{.aggregate = aggregate});
    Rng rng(type == FitnessType::mae ? 11 : aggregate == MccAggregate::pooled ? 10 : 14);
    std::uint64_t rejections = 0;
    for (int t = 0; t < 300; ++t) {
      const Phenotype p = decode(random_genome(30, 7, rng));
      const Evaluation full = exact.evaluate(p);
      // Bars below the exact fitness, on it and above it.
      const double bar = full.fitness * std::array{0.3, 0.6, 1.0, 1.2}[static_cast<std::size_t>(t % 4)];
      const Evaluation e = bounded.evaluate(p, bar);
      if (full.fitness <= bar) {
        REQUIRE_FALSE(e.rejected);
        REQUIRE(e.fitness == full.fitness);
        REQUIRE(e.confusion.tp == full.confusion.tp);
        REQUIRE(e.confusion.fn == full.confusion.fn);
      } else if (e.rejected) {
        ++rejections;
        REQUIRE(e.fitness > bar);
        REQUIRE(e.fitness <= full.fitness);
      } else {
        REQUIRE(e.fitness == full.fitness);
      }
      REQUIRE_FALSE(bounded.evaluate(p, full.fitness).rejected);
    }
    CHECK(rejections > 20);
    CHECK(bounded.stats().rejected == rejections);
    CHECK(bounded.stats().images_skipped >= rejections);
  }
}

TEST_CASE("the program memo recalls what evaluating again gives, and a rejection only under a bar its bound exceeds") {
  const auto samples = synthetic_samples(8, {24, 18}, 9);
  Evaluator memo(samples, FitnessType::mcc), fresh(samples, FitnessType::mcc, EvaluatorOptions{.memo_entries = 0});
  Rng rng(23);
  int recalled_rejections = 0, evaluated_again = 0;
  for (int t = 0; t < 200; ++t) {
    const Phenotype p = decode(random_genome(30, 7, rng));
    const Evaluation exact = fresh.evaluate(p);
    if (exact.fitness == 0 || exact.fitness == 1) continue;
    // A bar that rejects it, then a higher one that it may pass, then none.
    const std::uint64_t before = memo.stats().recalled;
    const Evaluation rejected = memo.evaluate(p, exact.fitness * 0.3);
    if (!rejected.rejected) continue;
    const Evaluation again = memo.evaluate(p, exact.fitness * 0.3);
    CHECK(memo.stats().recalled == before + 1);  // its bound still exceeds that bar
    CHECK(again.rejected);
    CHECK(again.fitness == rejected.fitness);
    ++recalled_rejections;
    const Evaluation passing = memo.evaluate(p, exact.fitness);  // the bound does not exceed it: evaluated again
    CHECK(memo.stats().recalled == before + 1);
    CHECK_FALSE(passing.rejected);
    CHECK(passing.fitness == exact.fitness);
    ++evaluated_again;
    // Now complete: recalled under any bar, and with none, with the fitness and counts of a fresh evaluation.
    for (const double bar : {kNoBar, exact.fitness * 0.3, exact.fitness}) {
      const Evaluation r = memo.evaluate(p, bar);
      CHECK(r.fitness == exact.fitness);
      CHECK(r.confusion.tp == exact.confusion.tp);
      CHECK(r.confusion.fp == exact.confusion.fp);
      CHECK_FALSE(r.rejected);
    }
    CHECK(memo.stats().recalled == before + 4);
  }
  CHECK(recalled_rejections > 10);
  CHECK(evaluated_again == recalled_rejections);
  CHECK(fresh.stats().recalled == 0);
}

TEST_CASE("the program memo keeps at most its capacity, the least recently used out first") {
  ProgramMemo memo(3);
  const auto key = [](std::uint64_t i) { return StructureKey{}.mix(i); };
  const auto evaluation = [](double f) {
    Evaluation e;
    e.fitness = f;
    return e;
  };
  for (std::uint64_t i = 0; i < 3; ++i) memo.insert(key(i), evaluation(0.1 * static_cast<double>(i)));
  REQUIRE(memo.find(key(0)) != nullptr);  // 0 is now the most recently used, 1 the least
  memo.insert(key(3), evaluation(0.3));
  CHECK(memo.size() == 3);
  CHECK(memo.find(key(1)) == nullptr);
  CHECK(memo.find(key(0))->fitness == 0.0);
  CHECK(memo.find(key(2))->fitness == Approx(0.2));
  memo.insert(key(2), evaluation(0.9));  // replaces, keeps the size
  CHECK(memo.size() == 3);
  CHECK(memo.find(key(2))->fitness == 0.9);
  ProgramMemo none(0);
  none.insert(key(0), evaluation(0.5));
  CHECK(none.find(key(0)) == nullptr);
}
