#include "cgpip/island/program_memo.hpp"

namespace cgpip {

const Evaluation* ProgramMemo::find(const StructureKey& program) {
  const auto it = index_.find(program);
  if (it == index_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second);
  return &it->second->evaluation;
}

void ProgramMemo::insert(const StructureKey& program, const Evaluation& evaluation) {
  if (capacity_ == 0) return;
  if (const auto it = index_.find(program); it != index_.end()) {
    it->second->evaluation = evaluation;
    lru_.splice(lru_.begin(), lru_, it->second);
    return;
  }
  if (index_.size() == capacity_) {
    index_.erase(lru_.back().program);
    lru_.pop_back();
  }
  lru_.push_front(Entry{program, evaluation});
  index_.emplace(program, lru_.begin());
}

}  // namespace cgpip
