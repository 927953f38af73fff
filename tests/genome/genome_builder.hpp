#pragma once
// Hand-written genomes for tests: nodes by function name.

#include <initializer_list>
#include <stdexcept>
#include <string>

#include "cgpip/functions/function_set.hpp"
#include "cgpip/genome/genome.hpp"

namespace cgpip::test {

inline int fn(const std::string& name) {
  const auto i = find_function(name);
  if (!i) throw std::invalid_argument("no function " + name);
  return *i;
}

inline Node node(const std::string& name, int c0 = 1, int c1 = 1, NodeParams p = {}) {
  Node n;
  n.function = fn(name);
  n.connections = {c0, c1};
  n.params = p;
  return n;
}

inline Genome genome(std::initializer_list<Node> nodes, double threshold = 100.0, int inputs = 7) {
  Genome g;
  g.nodes = nodes;
  g.threshold = threshold;
  g.input_count = inputs;
  return g;
}

}  // namespace cgpip::test
