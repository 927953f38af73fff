#pragma once
// The parameter genes of one CGP-IP node, as the genotype stores them (CGP-IP.md "Genotype").
// Functions receive the raw genes and sanitise them themselves (see ops.hpp), so a genome never
// needs repairing and every node always yields a valid image.

namespace cgpip {

struct NodeParams {
  double p0 = 0.0;      // real, -255..255
  int p1 = 0;           // integer, -16..16
  int p2 = 0;           // integer, -16..16
  int frequency = 0;    // Gabor frequency, 0..16
  int orientation = 0;  // Gabor orientation, -8..8
  bool operator==(const NodeParams&) const = default;
};

}  // namespace cgpip
