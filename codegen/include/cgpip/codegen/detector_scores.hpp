#pragma once
// A detector's scores on its training and validation images, with the polarity rule of the engine
// (README "Inverted detectors"): the detector is inverted when its training MCC is negative, and the
// validation score uses the polarity chosen on training, as the exported code does.

#include <optional>
#include <span>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "cgpip/genome/vote.hpp"
#include "cgpip/island/evaluator.hpp"
#include "cgpip/island/score_interval.hpp"

namespace cgpip::codegen {

struct DetectorScores {
  bool inverted = false;
  Scores training;                   // scores_of (island/evaluator.hpp)
  std::optional<Scores> validation;  // held_out_scores_of; none without validation images
  // Type B with validation images: the validation MCC with its interval over the images redrawn
  // (island/score_interval.hpp), since a handful of images is all it rests on.
  std::optional<ScoreInterval> validation_interval;
};

DetectorScores score_detector(const Phenotype& program, FitnessType type, std::span<const Sample> training,
                              std::span<const Sample> validation);

// The same for a vote of detectors (genome/vote.hpp), from its masks' counts: its polarity is its members', fixed
// on training, so both fitnesses are 1 - MCC and `inverted` is false.
DetectorScores score_vote(const Vote& vote, std::span<const Sample> training, std::span<const Sample> validation);

}  // namespace cgpip::codegen
