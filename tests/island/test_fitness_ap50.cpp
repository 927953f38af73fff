#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "cgpip/genome/interpreter.hpp"
#include "cgpip/instances/label_instances.hpp"
#include "cgpip/instances/match_instances.hpp"
#include "cgpip/island/evaluator.hpp"
#include "cgpip/island/evolution_strategy.hpp"
#include "island/synthetic.hpp"

using namespace cgpip;

namespace {

// The AP50 fitness computed here from the interpreter's masks: the mean AP of the connected components, in the
// polarity of the pooled MCC.
double reference_ap50_fitness(const Phenotype& p, const std::vector<Sample>& samples) {
  Confusion pooled;
  double ap = 0, inverted_ap = 0;
  for (const Sample& s : samples) {
    const cv::Mat mask = endpoint_mask(run_program(p, s.planes), p.endpoint, p.threshold, false);
    pooled += confusion_of_masks(mask, s.target);
    ap +=
        instances::match_instances(instances::label_instances(mask, instances::InstanceMethod::components), s.instances)
            .ap();
    inverted_ap += instances::match_instances(
                       instances::label_instances(255 - mask, instances::InstanceMethod::components), s.instances)
                       .ap();
  }
  return 1.0 - (pooled.mcc() < 0 ? inverted_ap : ap) / static_cast<double>(samples.size());
}

}  // namespace

TEST_CASE("the AP50 fitness is 1 - the mean AP of the mask's objects, as the interpreter's masks give it") {
  const std::vector<Sample> samples = test::disc_samples(3, 41);
  Evaluator ev(samples, FitnessType::mcc, EvaluatorOptions{.cache = false, .aggregate = MccAggregate::ap50});
  // Random programs, and mutants of the result of a short evolution on the AP50 fitness (random programs rarely
  // find an object).
  Rng rng(42);
  std::vector<Phenotype> programs;
  for (int k = 0; k < 100; ++k) programs.push_back(decode(random_genome(20, 7, rng, EndpointKinds::all())));
  StrategySettings es_settings;
  es_settings.mutation.endpoints = EndpointKinds::all();
  EvolutionStrategy es(ev, Rng(44), es_settings);
  es.set_parent(make_individual(random_genome(20, 7, rng, EndpointKinds::all()), ev));
  for (int g = 0; g < 300; ++g) es.step();
  // and mutants of its result, most of which find some of the objects
  for (int k = 0; k < 100; ++k) programs.push_back(decode(mutate(es.parent().genome, rng, es_settings.mutation)));
  int scored = 0;
  for (const Phenotype& p : programs) {
    const Evaluation e = ev.evaluate(p, 0.0);  // a bar of 0 rejects nothing: AP50 has no bound
    CHECK_FALSE(e.rejected);
    CHECK(e.fitness == Approx(reference_ap50_fitness(p, samples)).margin(1e-12));
    scored += e.fitness < 1.0;
  }
  CHECK(scored > 20);  // programs that found objects
  CHECK(es.parent().fitness() < 0.5);

  // Plane 2 above a threshold marks every disc: pixel-perfect, but the two touching discs are one object, which
  // matches one of them: 3 true positives and a missed object in each image, AP 3 / 4 where the pooled MCC is 1.
  Phenotype plane;  // no operation: the output is plane 2 itself, thresholded globally
  plane.input_count = 7;
  plane.output = Operand::plane(2);
  plane.threshold = 150;
  Evaluator pixel(samples, FitnessType::mcc, EvaluatorOptions{.cache = false});
  CHECK(pixel.evaluate(plane).fitness == Approx(0.0).margin(1e-12));
  CHECK(ev.evaluate(plane).fitness == Approx(1.0 - 3.0 / 4.0));
}

TEST_CASE("the AP50 fitness refuses images without instance labels and filters, naming the cause") {
  std::vector<Sample> samples = test::disc_samples(2, 43);
  samples[1].instances.release();
  const EvaluatorOptions ap50{.cache = false, .aggregate = MccAggregate::ap50};
  CHECK_THROWS_WITH(Evaluator(samples, FitnessType::mcc, ap50),
                    Catch::Contains("instance labels") && Catch::Contains(samples[1].name));
  samples[1].instances = cv::Mat::zeros(10, 10, CV_32SC1);  // not the image's size
  CHECK_THROWS_WITH(Evaluator(samples, FitnessType::mcc, ap50), Catch::Contains(samples[1].name));
  CHECK(parse_mcc_aggregate("ap50") == MccAggregate::ap50);
  CHECK(to_string(MccAggregate::ap50) == "ap50");
}
