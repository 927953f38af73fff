// A best.json that someone shared: read with the nesting limit, checked field by field as a detector or a vote, then
// decoded and run on images, as `cgpip apply`, `export` and the server do. What a file may fail with is a
// JsonInputError or GenomeFormatError naming the cause; any other exception or a sanitizer report is a
// finding. A detector that reads other planes than the images have is refused by its callers before it runs.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "cgpip/island/evaluator.hpp"
#include "fuzz_images.hpp"

using namespace cgpip;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<Sample> samples = fuzz::random_samples(2, {32, 24}, 5);
  static Evaluator masks(samples, FitnessType::mcc, EvaluatorOptions{false, 0});
  // As `cgpip apply` and `export` read it: one detector or a vote of several (version 3).
  VoteFile file;
  try {
    file = vote_from_json(parse_bounded_json(std::string_view(reinterpret_cast<const char*>(data), size)));
  } catch (const JsonInputError&) {
    return 0;
  } catch (const GenomeFormatError&) {
    return 0;
  }
  std::size_t nodes = 0;
  for (const Detector& d : file.vote.members) nodes += d.genome.nodes.size();
  const Genome& genome = file.vote.members.front().genome;
  if (genome.input_count != masks.plane_count() || nodes > 200) return 0;
  if (file.vote.single()) {
    masks.evaluate(decode(genome));
    return 0;
  }
  const std::vector<Phenotype> programs = decode(file.vote);
  for (const Sample& s : samples) vote_result(file.vote, programs, s.planes);
  return 0;
}
