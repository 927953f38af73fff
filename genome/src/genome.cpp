#include "cgpip/genome/genome.hpp"

#include <cmath>
#include <sstream>

#include "cgpip/functions/function_set.hpp"

namespace cgpip {

Genome random_genome(int graph_length, int input_count, Rng& rng, EndpointKinds endpoints) {
  const int function_count = static_cast<int>(function_set().size());
  Genome g;
  g.input_count = input_count;
  g.nodes.resize(static_cast<std::size_t>(graph_length));
  for (Node& n : g.nodes) {
    n.function = rng.uniform_int(0, function_count - 1);
    n.connections = {rng.uniform_int(1, graph_length), rng.uniform_int(1, graph_length)};
    n.params.p0 = rng.uniform_real(-GeneRanges::kP0Max, GeneRanges::kP0Max);
    n.params.p1 = rng.uniform_int(-GeneRanges::kP12Max, GeneRanges::kP12Max);
    n.params.p2 = rng.uniform_int(-GeneRanges::kP12Max, GeneRanges::kP12Max);
    n.params.frequency = rng.uniform_int(0, GeneRanges::kFrequencyMax);
    n.params.orientation = rng.uniform_int(-GeneRanges::kOrientationMax, GeneRanges::kOrientationMax);
  }
  // The threshold starts in the middle of its range rather than anywhere in it: images are nominally
  // 0..255, and since the threshold barely moves (1% of offspring, by up to 10%), a start near either end
  // would make every program rescale its output before it could score at all.
  g.threshold = kInitialThreshold;
  if (!endpoints.only_global()) {
    g.endpoint.kind = endpoints.nth(rng.uniform_int(0, endpoints.count() - 1));
    g.endpoint.block_radius = rng.uniform_int(1, EndpointGenes::kBlockRadiusMax);
  }
  return g;
}

namespace {

template <class T>
std::string out_of_range(const std::string& field, T value, T lo, T hi) {
  std::ostringstream s;
  s << field << " = " << value << " is outside " << lo << ".." << hi;
  return s.str();
}

}  // namespace

std::string validate(const Genome& g) {
  const int length = g.graph_length();
  if (length < 1 || length > GeneRanges::kMaxGraphLength)
    return out_of_range("graph length", length, 1, GeneRanges::kMaxGraphLength);
  if (g.input_count < 1 || g.input_count > GeneRanges::kMaxInputs)
    return out_of_range("input_count", g.input_count, 1, GeneRanges::kMaxInputs);
  if (!std::isfinite(g.threshold) || g.threshold < 0.0 || g.threshold > GeneRanges::kThresholdMax)
    return out_of_range("threshold", g.threshold, 0.0, GeneRanges::kThresholdMax);
  if (std::string problem = validate(g.endpoint); !problem.empty()) return problem;
  const int function_count = static_cast<int>(function_set().size());
  for (int i = 0; i < length; ++i) {
    const Node& n = g.nodes[static_cast<std::size_t>(i)];
    const std::string at = "nodes[" + std::to_string(i) + "].";
    if (n.function < 0 || n.function >= function_count)
      return out_of_range(at + "function", n.function, 0, function_count - 1);
    for (int c = 0; c < 2; ++c)
      if (n.connections[c] < 1 || n.connections[c] > length)
        return out_of_range(at + "connections[" + std::to_string(c) + "]", n.connections[c], 1, length);
    const NodeParams& p = n.params;
    if (!std::isfinite(p.p0) || std::abs(p.p0) > GeneRanges::kP0Max)
      return out_of_range(at + "p0", p.p0, -GeneRanges::kP0Max, GeneRanges::kP0Max);
    if (std::abs(p.p1) > GeneRanges::kP12Max)
      return out_of_range(at + "p1", p.p1, -GeneRanges::kP12Max, GeneRanges::kP12Max);
    if (std::abs(p.p2) > GeneRanges::kP12Max)
      return out_of_range(at + "p2", p.p2, -GeneRanges::kP12Max, GeneRanges::kP12Max);
    if (p.frequency < 0 || p.frequency > GeneRanges::kFrequencyMax)
      return out_of_range(at + "frequency", p.frequency, 0, GeneRanges::kFrequencyMax);
    if (std::abs(p.orientation) > GeneRanges::kOrientationMax)
      return out_of_range(at + "orientation", p.orientation, -GeneRanges::kOrientationMax, GeneRanges::kOrientationMax);
  }
  return {};
}

}  // namespace cgpip
