#include "cgpip/codegen/detector_scores.hpp"

#include "cgpip/island/evaluator.hpp"
#include "cgpip/island/vote_scores.hpp"

namespace cgpip::codegen {

namespace {

Evaluation evaluate_on(const Phenotype& program, FitnessType type, std::span<const Sample> samples) {
  Evaluator evaluator(samples, type, EvaluatorOptions{.cache = false});
  return evaluator.evaluate(program);
}

}  // namespace

DetectorScores score_detector(const Phenotype& program, FitnessType type, std::span<const Sample> training,
                              std::span<const Sample> validation) {
  DetectorScores d;
  const Evaluation t = evaluate_on(program, type, training);
  d.inverted = type == FitnessType::mcc && t.confusion.mcc() < 0;
  d.training = scores_of(t, d.inverted);
  if (validation.empty()) return d;
  if (type != FitnessType::mcc) {
    d.validation = held_out_scores_of(evaluate_on(program, type, validation), type, d.inverted);
    return d;
  }
  // Each image alone, for the interval; their counts add up to the evaluation of all of them at once.
  Evaluation all;
  std::vector<Confusion> per_image;
  for (const Sample& v : validation) {
    const Evaluation one = evaluate_on(program, type, std::span<const Sample>(&v, 1));
    all.confusion += one.confusion;
    per_image.push_back(held_out_scores_of(one, type, d.inverted).confusion);
  }
  d.validation = held_out_scores_of(all, type, d.inverted);
  d.validation_interval = mcc_interval(per_image);
  return d;
}

DetectorScores score_vote(const Vote& vote, std::span<const Sample> training, std::span<const Sample> validation) {
  const std::vector<Phenotype> programs = decode(vote);
  DetectorScores d;
  d.training = scores_of_counts(vote_on_images(vote, programs, training).pooled);
  if (validation.empty()) return d;
  const VoteOnImages held = vote_on_images(vote, programs, validation);
  d.validation = scores_of_counts(held.pooled);
  d.validation_interval = mcc_interval(held.per_image);
  return d;
}

}  // namespace cgpip::codegen
