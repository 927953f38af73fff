#pragma once
// A detector's scores on its training and validation images, with the polarity rule of the engine
// (README "Inverted detectors"): the detector is inverted when its training MCC is negative, and the
// validation score uses the polarity chosen on training, as the exported code does.

#include <optional>
#include <span>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "cgpip/island/fitness.hpp"

namespace cgpip {

struct SetScore {
  double fitness = 1.0;      // the engine's fitness on this set (1 - |MCC| on training, 1 - MCC on validation)
  Confusion confusion;       // Type B, after inversion when the detector is inverted
  double mean_abs_error = 0;  // Type A
  double mcc() const { return confusion.mcc(); }
};

struct DetectorScores {
  bool inverted = false;
  SetScore training;
  std::optional<SetScore> validation;  // none without validation images
};

DetectorScores score_detector(const Phenotype& program, FitnessType type, std::span<const Sample> training,
                              std::span<const Sample> validation);

}  // namespace cgpip
