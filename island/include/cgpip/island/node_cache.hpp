#pragma once
// Results of image operations kept across individuals, keyed on the structure of the subgraph that made
// them (not on node positions), least recently used first out, bounded by the bytes the images hold.
// In a 1+4 strategy an offspring shares most of its program with its parent, so most of its
// operations are found here.

#include <cstddef>
#include <list>
#include <memory>
#include <unordered_map>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "cgpip/genome/structure_key.hpp"

namespace cgpip {

// One operation's output on every image of the set, in sample order.
using ImageSet = std::vector<cv::Mat>;
using SharedImageSet = std::shared_ptr<const ImageSet>;

class NodeCache {
 public:
  explicit NodeCache(std::size_t budget_bytes) : budget_(budget_bytes) {}

  // The entry, marked as most recently used, or null.
  SharedImageSet find(const StructureKey& key);
  // Evicts least recently used entries until the new one fits. An entry larger than the whole budget
  // is not kept. Users of an evicted entry keep their own reference.
  void insert(const StructureKey& key, SharedImageSet images);
  void clear();

  std::size_t bytes() const { return bytes_; }
  std::size_t budget() const { return budget_; }
  std::size_t size() const { return index_.size(); }
  std::size_t peak_bytes() const { return peak_bytes_; }

  static std::size_t bytes_of(const ImageSet& images);

 private:
  struct Entry {
    StructureKey key;
    SharedImageSet images;
    std::size_t bytes;
  };
  std::size_t budget_;
  std::size_t bytes_ = 0;
  std::size_t peak_bytes_ = 0;
  std::list<Entry> lru_;  // front = most recently used
  std::unordered_map<StructureKey, std::list<Entry>::iterator, StructureKeyHash> index_;
};

}  // namespace cgpip
