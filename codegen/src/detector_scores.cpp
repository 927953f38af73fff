#include "cgpip/codegen/detector_scores.hpp"

#include "cgpip/island/evaluator.hpp"

namespace cgpip {

namespace {

Evaluation evaluate_on(const Phenotype& program, FitnessType type, std::span<const Sample> samples) {
  Evaluator evaluator(samples, type, EvaluatorOptions{.cache = false});
  return evaluator.evaluate(program);
}

SetScore set_score(const Evaluation& e, bool inverted) {
  SetScore s;
  s.fitness = e.fitness;
  s.mean_abs_error = e.mean_abs_error;
  s.confusion = inverted ? e.confusion.inverted() : e.confusion;
  return s;
}

}  // namespace

DetectorScores score_detector(const Phenotype& program, FitnessType type, std::span<const Sample> training,
                              std::span<const Sample> validation) {
  DetectorScores d;
  const Evaluation t = evaluate_on(program, type, training);
  d.inverted = type == FitnessType::mcc && t.confusion.mcc() < 0;
  d.training = set_score(t, d.inverted);
  if (!validation.empty()) {
    SetScore v = set_score(evaluate_on(program, type, validation), d.inverted);
    // The polarity is fixed by training, so this is what the exported code scores.
    if (type == FitnessType::mcc) v.fitness = 1.0 - v.confusion.mcc();
    d.validation = v;
  }
  return d;
}

}  // namespace cgpip
