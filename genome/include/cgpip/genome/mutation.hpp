#pragma once
// Mutation exactly as the spec's "Mutation" section: a fixed share of all node genes, each picked with
// equal probability and redrawn by its own rule; the threshold separately with a small probability. The endpoint
// genes (endpoint.hpp), when the search may choose an endpoint, likewise.

#include "cgpip/genome/genome.hpp"
#include "cgpip/genome/rng.hpp"

namespace cgpip {

struct MutationSettings {
  double gene_rate = 0.10;       // share of the 8·L node genes mutated in each offspring
  double threshold_rate = 0.01;  // probability that the threshold is mutated
  // The endpoints the search may choose from. With the global threshold alone, no endpoint gene is ever drawn or
  // changed, so the random numbers, and the run, are the thesis' own.
  EndpointKinds endpoints = EndpointKinds::thesis();
  // Probability that one endpoint gene (kind, block radius or offset, equally likely) is mutated. Higher than the
  // threshold's: the kind is a switch with few values, and a run of 30,000 evaluations should try each often.
  double endpoint_rate = 0.05;
};

// round(gene_rate · 8 · L) distinct genes, at least one.
int mutated_gene_count(int graph_length, const MutationSettings& settings);

Genome mutate(const Genome& parent, Rng& rng, const MutationSettings& settings = {});

}  // namespace cgpip
