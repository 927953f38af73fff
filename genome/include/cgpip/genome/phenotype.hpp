#pragma once
// Decoding a genome into the program it runs (Algorithm 1 and 2 of the thesis).
//
// Rules fixed here (CGP-IP.md: "yours to fix"), used by the interpreter, the evaluator and generated code:
// - Only active nodes run, in ascending genome order. The input pointer starts at plane 0 for every
//   frame and only active INP/INPP/SKIP nodes move it:
//     INP  returns plane[ptr], then ptr = ptr + 1;
//     INPP sets ptr = ptr - 1, then returns plane[ptr];
//     SKIP sets ptr = ptr + (int)P0 (truncated toward zero), then returns plane[ptr];
//   all modulo the number of planes. A connection reaching past the start of the genome reads
//   plane[ptr] as it is when its node runs.
// - Because that order is fixed, decoding resolves every input reference to a concrete plane. INP,
//   INPP, SKIP and NOP do no image work and vanish from the program; what remains is a DAG of image
//   operations over input planes.
// - Nodes with the same structure (function, genes read, inputs) are merged and computed once.
// - Two genomes have the same phenotype when their programs have the same structure and the same
//   endpoint (the threshold, for the global threshold; the block radius and offset, for the adaptive one; nothing,
//   for Otsu): inactive genes and genes a function does not read make no difference.

#include <vector>

#include "cgpip/functions/node_params.hpp"
#include "cgpip/genome/genome.hpp"
#include "cgpip/genome/structure_key.hpp"

namespace cgpip {

// What an operation reads: an input plane or the result of an earlier operation.
struct Operand {
  enum class Kind : unsigned char { plane, op } kind = Kind::plane;
  int index = 0;
  bool operator==(const Operand&) const = default;
  static Operand plane(int i) { return {Kind::plane, i}; }
  static Operand op(int i) { return {Kind::op, i}; }
};

struct Operation {
  int function = 0;             // index into function_set(); never NOP or an input-pointer function
  NodeParams params;            // genes the function does not read are zero
  std::vector<Operand> inputs;  // exactly arity operands
  int genome_node = 0;          // first genome node that computes it (names it in generated code)
  StructureKey key;             // structure of the whole subgraph ending here
};

struct Phenotype {
  std::vector<Operation> ops;  // topological order
  Operand output;
  double threshold = 0.0;
  EndpointGenes endpoint;
  int input_count = 0;
  std::vector<int> active_nodes;  // genome indices marked active by Algorithm 1, ascending
  StructureKey output_key;        // structure of the output image, before thresholding
  StructureKey key;               // identity: output structure and endpoint (with the threshold when it reads it)

  bool operator==(const Phenotype& other) const { return key == other.key; }
};

// Active genome nodes (Algorithm 1): the last node and every node it transitively reads.
std::vector<int> active_nodes(const Genome& genome);

// The genome must be valid (see validate()).
Phenotype decode(const Genome& genome);

StructureKey plane_key(int plane);

}  // namespace cgpip
