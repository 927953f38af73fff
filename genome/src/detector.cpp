#include "cgpip/genome/detector.hpp"

#include "cgpip/functions/ops.hpp"

namespace cgpip {

std::string_view to_string(FitnessType type) { return type == FitnessType::mcc ? "mcc" : "mae"; }

std::optional<FitnessType> parse_fitness_type(std::string_view name) {
  if (name == "mcc") return FitnessType::mcc;
  if (name == "mae") return FitnessType::mae;
  return std::nullopt;
}

std::string_view to_string(Endpoint) { return "genome-threshold"; }

std::optional<Endpoint> parse_endpoint(std::string_view name) {
  if (name == "genome-threshold") return Endpoint::genome_threshold;
  return std::nullopt;
}

cv::Mat detector_result(const Detector& d, const cv::Mat& program_output) {
  if (!d.binary()) return ops::saturate8(program_output);
  switch (d.endpoint) {
    case Endpoint::genome_threshold:
      break;
  }
  return ops::binarize(program_output, d.genome.threshold, d.inverted);
}

}  // namespace cgpip
