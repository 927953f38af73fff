#include "cgpip/island/node_cache.hpp"

namespace cgpip {

std::size_t NodeCache::bytes_of(const ImageSet& images) {
  std::size_t bytes = 0;
  for (const cv::Mat& m : images) bytes += m.total() * m.elemSize();
  return bytes;
}

SharedImageSet NodeCache::find(const StructureKey& key) {
  const auto it = index_.find(key);
  if (it == index_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second);
  return it->second->images;
}

void NodeCache::insert(const StructureKey& key, SharedImageSet images) {
  const std::size_t size = bytes_of(*images);
  if (size > budget_) return;
  if (const auto it = index_.find(key); it != index_.end()) {
    bytes_ -= it->second->bytes;
    lru_.erase(it->second);
    index_.erase(it);
  }
  while (bytes_ + size > budget_ && !lru_.empty()) {
    bytes_ -= lru_.back().bytes;
    index_.erase(lru_.back().key);
    lru_.pop_back();
  }
  lru_.push_front(Entry{key, std::move(images), size});
  index_.emplace(key, lru_.begin());
  bytes_ += size;
  if (bytes_ > peak_bytes_) peak_bytes_ = bytes_;
}

void NodeCache::clear() {
  lru_.clear();
  index_.clear();
  bytes_ = 0;
}

}  // namespace cgpip
