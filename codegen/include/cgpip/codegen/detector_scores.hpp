#pragma once
// A detector's scores on its training and validation images, with the polarity rule of the engine
// (README "Inverted detectors"): the detector is inverted when its training MCC is negative, and the
// validation score uses the polarity chosen on training, as the exported code does.

#include <optional>
#include <span>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "cgpip/island/evaluator.hpp"

namespace cgpip::codegen {

struct DetectorScores {
  bool inverted = false;
  Scores training;                   // scores_of (island/evaluator.hpp)
  std::optional<Scores> validation;  // held_out_scores_of; none without validation images
};

DetectorScores score_detector(const Phenotype& program, FitnessType type, std::span<const Sample> training,
                              std::span<const Sample> validation);

}  // namespace cgpip::codegen
