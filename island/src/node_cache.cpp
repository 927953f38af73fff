#include "cgpip/island/node_cache.hpp"

namespace cgpip {

cv::Mat NodeCache::find(const ImageKey& key) {
  const auto it = index_.find(key);
  if (it == index_.end()) return {};
  lru_.splice(lru_.begin(), lru_, it->second);
  return it->second->image;
}

void NodeCache::insert(const ImageKey& key, const cv::Mat& image) {
  const std::size_t size = image.total() * image.elemSize();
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
  lru_.push_front(Entry{key, image, size});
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
