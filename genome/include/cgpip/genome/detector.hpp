#pragma once
// A detector: an evolved genome together with what decides how its output is used. The genome alone is not
// enough to reproduce what training scored: a Type B detector whose training MCC was negative marks the
// background unless its threshold is inverted (README "Inverted detectors"), and a Type A program's output is
// the result, not something to threshold. Every place that runs a trained detector (cgpip apply, the training
// outputs, the export, deploy's reference) takes this one value, so they cannot disagree about it; its file
// format is genome_json.hpp's version 2.

#include <opencv2/core/mat.hpp>

#include "cgpip/genome/fitness_type.hpp"
#include "cgpip/genome/genome.hpp"

namespace cgpip {

struct Detector {
  Genome genome;
  FitnessType fitness_type = FitnessType::mcc;
  bool inverted = false;  // mcc only: the object is the complement of what the endpoint marks

  // A mask (Type B), or a filtered image (Type A).
  bool binary() const { return fitness_type == FitnessType::mcc; }
  bool operator==(const Detector&) const = default;
};

// How its output becomes a mask is the genome's endpoint (endpoint.hpp): an evolved gene, so it is part of the
// genome that islands exchange, not a setting of the detector.
EndpointKind endpoint_kind(const Detector& d);

// What the detector gives for one output of its program (run_program of decode(d.genome), which the caller
// decodes once for many frames): CV_8UC1, the mask (0/255) when binary(), else the output saturated to 8 bit.
cv::Mat detector_result(const Detector& d, const cv::Mat& program_output);

}  // namespace cgpip
