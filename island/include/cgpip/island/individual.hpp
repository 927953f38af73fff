#pragma once
// One member of an island's population: the genome, the program it decodes to, and how well that program scored.

#include "cgpip/genome/genome.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "cgpip/island/evaluator.hpp"

namespace cgpip {

struct Individual {
  Genome genome;
  Phenotype program;
  Evaluation evaluation;
  double fitness() const { return evaluation.fitness; }
};

inline Individual make_individual(Genome genome, Evaluator& evaluator) {
  Individual ind{std::move(genome), {}, {}};
  ind.program = decode(ind.genome);
  ind.evaluation = evaluator.evaluate(ind.program);
  return ind;
}

}  // namespace cgpip
