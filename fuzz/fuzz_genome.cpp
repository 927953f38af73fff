// A best.json that someone shared: read with the nesting limit, checked field by field as a detector, then
// decoded and run on images, as `cgpip apply`, `export` and the server do. What a file may fail with is a
// JsonInputError or GenomeFormatError naming the cause; any other exception or a sanitizer report is a
// finding. A detector that reads other planes than the images have is refused by its callers before it runs.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include <opencv2/core.hpp>

#include "cgpip/datasets/planes.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "cgpip/island/evaluator.hpp"

using namespace cgpip;

namespace {

std::vector<Sample> images() {
  std::vector<Sample> out;
  cv::RNG rng(5);
  for (int i = 0; i < 2; ++i) {
    Sample s;
    s.name = "s" + std::to_string(i);
    s.frame = cv::Mat(24, 32, CV_8UC3);
    rng.fill(s.frame, cv::RNG::UNIFORM, 0, 255);
    s.planes = frame_to_planes(s.frame);
    s.target = cv::Mat::zeros(24, 32, CV_8UC1);
    s.target(cv::Rect(8, 6, 12, 10)).setTo(255);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<Sample> samples = images();
  static Evaluator masks(samples, FitnessType::mcc, EvaluatorOptions{false, 0});
  DetectorFile file;
  try {
    file = detector_from_json(parse_bounded_json(std::string_view(reinterpret_cast<const char*>(data), size)));
  } catch (const JsonInputError&) {
    return 0;
  } catch (const GenomeFormatError&) {
    return 0;
  }
  const Genome& genome = file.detector.genome;
  if (genome.input_count != masks.plane_count() || genome.nodes.size() > 200) return 0;
  masks.evaluate(decode(genome));
  return 0;
}
