#pragma once
// The evaluations of the programs evaluated lately, keyed on the program's identity (Phenotype::key), least
// recently used first out. Neutral drift in a 1+4 strategy keeps making programs it made before: mutations undo
// one another, and a small parent has few variants. On the reference workload (bench_evaluator) a sixth of the
// offspring whose program differs from the parent's repeat one of the thousand programs evaluated before them.
// An entry is about 150 bytes with its list and index nodes, where the node cache's are images of 300 KiB at
// 320x240 (node_cache.hpp), so a few thousand cost little, and a repeat costs no image operation and no count.
//
// A recalled evaluation is what evaluating again would give: the fitness is a function of the program and the
// images alone. One that was rejected early holds only a bound, so the evaluator recalls it only under a bar
// that the bound still exceeds (evaluator.cpp).

#include <cstddef>

#include "cgpip/genome/structure_key.hpp"
#include "cgpip/island/evaluation.hpp"
#include "cgpip/island/lru_map.hpp"

namespace cgpip {

class ProgramMemo {
 public:
  explicit ProgramMemo(std::size_t capacity) : entries_(capacity) {}

  // The evaluation kept for the program, marked as most recently used, or null.
  const Evaluation* find(const StructureKey& program) { return entries_.find(program); }
  // Keeps it, replacing what was kept for the program, and drops the least recently used beyond the capacity.
  void insert(const StructureKey& program, const Evaluation& evaluation) { entries_.insert(program, evaluation, 1); }

  std::size_t size() const { return entries_.size(); }
  std::size_t capacity() const { return entries_.budget(); }

 private:
  LruMap<StructureKey, Evaluation, StructureKeyHash> entries_;  // each costs 1
};

}  // namespace cgpip
