#pragma once
// A map that holds at most a budget of cost, the least recently used entry out first: the one mechanism of the node
// cache (each image costs its bytes) and of the program memo (each evaluation costs 1). An entry that costs more
// than the whole budget is not kept, so a budget of 0 keeps nothing.

#include <cstddef>
#include <list>
#include <unordered_map>
#include <utility>

namespace cgpip {

template <class Key, class Value, class Hash>
class LruMap {
 public:
  explicit LruMap(std::size_t budget) : budget_(budget) {}

  // The value kept for the key, marked as most recently used, or null.
  Value* find(const Key& key) {
    const auto it = index_.find(key);
    if (it == index_.end()) return nullptr;
    lru_.splice(lru_.begin(), lru_, it->second);
    return &it->second->value;
  }

  // Keeps the value as the most recently used, replacing what was kept for the key, and drops the least recently
  // used entries until it fits.
  void insert(const Key& key, Value value, std::size_t cost) {
    if (cost > budget_) return;
    if (const auto it = index_.find(key); it != index_.end()) {
      used_ -= it->second->cost;
      lru_.erase(it->second);
      index_.erase(it);
    }
    while (used_ + cost > budget_ && !lru_.empty()) {
      used_ -= lru_.back().cost;
      index_.erase(lru_.back().key);
      lru_.pop_back();
    }
    lru_.push_front(Entry{key, std::move(value), cost});
    index_.emplace(key, lru_.begin());
    used_ += cost;
    if (used_ > peak_) peak_ = used_;
  }

  void clear() {
    lru_.clear();
    index_.clear();
    used_ = 0;
  }

  std::size_t used() const { return used_; }
  std::size_t budget() const { return budget_; }
  std::size_t size() const { return index_.size(); }
  std::size_t peak() const { return peak_; }

 private:
  struct Entry {
    Key key;
    Value value;
    std::size_t cost;
  };
  std::size_t budget_;
  std::size_t used_ = 0;
  std::size_t peak_ = 0;
  std::list<Entry> lru_;  // front = most recently used
  std::unordered_map<Key, typename std::list<Entry>::iterator, Hash> index_;
};

}  // namespace cgpip
