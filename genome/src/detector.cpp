#include "cgpip/genome/detector.hpp"

#include "cgpip/functions/ops.hpp"

namespace cgpip {

std::string_view to_string(FitnessType type) { return type == FitnessType::mcc ? "mcc" : "mae"; }

std::optional<FitnessType> parse_fitness_type(std::string_view name) {
  if (name == "mcc") return FitnessType::mcc;
  if (name == "mae") return FitnessType::mae;
  return std::nullopt;
}

EndpointKind endpoint_kind(const Detector& d) { return d.genome.endpoint.kind; }

cv::Mat detector_result(const Detector& d, const cv::Mat& program_output) {
  if (!d.binary()) return ops::saturate8(program_output);
  return endpoint_mask(program_output, d.genome.endpoint, d.genome.threshold, d.inverted);
}

}  // namespace cgpip
