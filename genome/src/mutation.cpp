#include "cgpip/genome/mutation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "cgpip/functions/function_set.hpp"

namespace cgpip {

int mutated_gene_count(int graph_length, const MutationSettings& settings) {
  const double genes = static_cast<double>(graph_length) * kGenesPerNode;
  return std::clamp(static_cast<int>(std::lround(settings.gene_rate * genes)), 1, graph_length * kGenesPerNode);
}

namespace {

void mutate_gene(Node& n, int gene, int graph_length, int function_count, Rng& rng) {
  NodeParams& p = n.params;
  switch (gene) {
    case 0:
      n.function = rng.uniform_int(0, function_count - 1);
      break;
    case 1:
      n.connections[0] = rng.uniform_int(1, graph_length);
      break;
    case 2:
      n.connections[1] = rng.uniform_int(1, graph_length);
      break;
    case 3:
      // Half of the time a fresh value, half of the time a relative nudge of up to ±10%.
      if (rng.chance(0.5))
        p.p0 = rng.uniform_real(-GeneRanges::kP0Max, GeneRanges::kP0Max);
      else
        p.p0 = std::clamp(p.p0 * (1.0 + rng.uniform_real(-0.1, 0.1)), -GeneRanges::kP0Max, GeneRanges::kP0Max);
      break;
    case 4:
      p.p1 = rng.uniform_int(-GeneRanges::kP12Max, GeneRanges::kP12Max);
      break;
    case 5:
      p.p2 = rng.uniform_int(-GeneRanges::kP12Max, GeneRanges::kP12Max);
      break;
    case 6:
      p.frequency = rng.uniform_int(0, GeneRanges::kFrequencyMax);
      break;
    default:
      p.orientation = rng.uniform_int(-GeneRanges::kOrientationMax, GeneRanges::kOrientationMax);
      break;
  }
}

// Half of the time a fresh value, half of the time a step of up to ±step: the offset and the block radius act
// like thresholds, which are found by small moves once roughly right.
int redraw_or_step(int value, int lo, int hi, int step, Rng& rng) {
  if (rng.chance(0.5)) return rng.uniform_int(lo, hi);
  return std::clamp(value + rng.uniform_int(-step, step), lo, hi);
}

void mutate_endpoint(EndpointGenes& e, const EndpointKinds& kinds, Rng& rng) {
  switch (rng.uniform_int(0, 2)) {
    case 0:
      e.kind = kinds.nth(rng.uniform_int(0, kinds.count() - 1));
      break;
    case 1:
      e.block_radius = redraw_or_step(e.block_radius, 1, EndpointGenes::kBlockRadiusMax, 4, rng);
      break;
    default:
      e.offset = redraw_or_step(e.offset, -EndpointGenes::kOffsetMax, EndpointGenes::kOffsetMax, 4, rng);
      break;
  }
}

}  // namespace

Genome mutate(const Genome& parent, Rng& rng, const MutationSettings& settings) {
  Genome child = parent;
  const int length = parent.graph_length();
  const int total = length * kGenesPerNode;
  const int count = mutated_gene_count(length, settings);
  const int function_count = static_cast<int>(function_set().size());

  // Partial Fisher-Yates: `count` distinct genes, each equally likely.
  std::vector<int> genes(static_cast<std::size_t>(total));
  std::iota(genes.begin(), genes.end(), 0);
  for (int k = 0; k < count; ++k) {
    const int pick = rng.uniform_int(k, total - 1);
    std::swap(genes[static_cast<std::size_t>(k)], genes[static_cast<std::size_t>(pick)]);
    const int gene = genes[static_cast<std::size_t>(k)];
    mutate_gene(child.nodes[static_cast<std::size_t>(gene / kGenesPerNode)], gene % kGenesPerNode, length,
                function_count, rng);
  }
  if (rng.chance(settings.threshold_rate))
    child.threshold = std::clamp(child.threshold * (1.0 + rng.uniform_real(-0.1, 0.1)), 0.0, GeneRanges::kThresholdMax);
  if (!settings.endpoints.only_global() && rng.chance(settings.endpoint_rate))
    mutate_endpoint(child.endpoint, settings.endpoints, rng);
  return child;
}

}  // namespace cgpip
