#pragma once
// The CGP-IP genotype (CGP-IP.md "Genotype"): a fixed-length list of nodes and a threshold, and the genes of the
// endpoint that turns the output into a mask (endpoint.hpp).

#include <array>
#include <string>
#include <vector>

#include "cgpip/functions/node_params.hpp"
#include "cgpip/genome/endpoint.hpp"
#include "cgpip/genome/rng.hpp"

namespace cgpip {

// Gene ranges of the spec. Connections count nodes back, 1..graph length.
struct GeneRanges {
  static constexpr double kP0Max = 255.0;
  static constexpr int kP12Max = 16;
  static constexpr int kFrequencyMax = 16;
  static constexpr int kOrientationMax = 8;
  static constexpr double kThresholdMax = 255.0;
  static constexpr int kMaxInputs = 256;
  static constexpr int kMaxGraphLength = 100000;
};

inline constexpr int kDefaultGraphLength = 50;
inline constexpr double kInitialThreshold = 127.5;
inline constexpr int kGenesPerNode = 8;  // function, 2 connections, p0, p1, p2, frequency, orientation

struct Node {
  int function = 0;
  std::array<int, 2> connections{1, 1};
  NodeParams params;
  bool operator==(const Node&) const = default;
};

struct Genome {
  std::vector<Node> nodes;
  double threshold = 127.5;
  // Number of input planes the genome was evolved for: the input pointer wraps around it.
  int input_count = 7;
  EndpointGenes endpoint;  // the global threshold unless the search may choose another endpoint
  int graph_length() const { return static_cast<int>(nodes.size()); }
  bool operator==(const Genome&) const = default;
};

// Every node gene uniform in its range; the threshold at kInitialThreshold. When `endpoints` offers more than the
// global threshold, the endpoint kind is drawn from them after the nodes, with the block radius uniform and the
// offset 0; otherwise nothing more is drawn, as in the thesis.
Genome random_genome(int graph_length, int input_count, Rng& rng, EndpointKinds endpoints = EndpointKinds::thesis());

// Empty when the genome is well-formed, else a message naming the first bad field, e.g.
// "nodes[3].connections[1] = 0 is outside 1..50".
std::string validate(const Genome& genome);

}  // namespace cgpip
