#pragma once
// Mutation exactly as the spec's "Mutation" section: a fixed share of all node genes, each picked with
// equal probability and redrawn by its own rule; the threshold separately with a small probability.

#include "cgpip/genome/genome.hpp"
#include "cgpip/genome/rng.hpp"

namespace cgpip {

struct MutationSettings {
  double gene_rate = 0.10;       // share of the 8·L node genes mutated in each offspring
  double threshold_rate = 0.01;  // probability that the threshold is mutated
};

// round(gene_rate · 8 · L) distinct genes, at least one.
int mutated_gene_count(int graph_length, const MutationSettings& settings);

Genome mutate(const Genome& parent, Rng& rng, const MutationSettings& settings = {});

}  // namespace cgpip
