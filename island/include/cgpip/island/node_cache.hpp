#pragma once
// Images computed by operations, kept across individuals, keyed on the structure of the subgraph that made
// them (not on node positions) and on the training image, least recently used first out, bounded by the bytes
// the images hold. In a 1+4 strategy an offspring shares most of its program with its parent, so the parent's
// costly operations are found here. One entry per image, not per image set: an offspring rejected after a few
// images (evaluator.hpp) leaves only those images behind, and a later one computes only what it lacks.
// It pays 1.1-1.7x on the reference workload (bench_evaluator), less than one might hope, because little work
// repeats: even keeping every costly image saves only a quarter of the operations, and costs more in fresh
// memory than it saves. So it is bounded small (128 MiB an island) rather than grown. Whole programs that repeat
// are recalled before any of their images is looked for here (program_memo.hpp).

#include <cstddef>
#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "cgpip/genome/structure_key.hpp"
#include "cgpip/island/lru_map.hpp"

namespace cgpip {

struct ImageKey {
  StructureKey op;
  std::uint32_t sample = 0;
  bool operator==(const ImageKey&) const = default;
};

struct ImageKeyHash {
  std::size_t operator()(const ImageKey& k) const noexcept {
    return StructureKeyHash{}(k.op) ^ (static_cast<std::size_t>(k.sample) * 0x9e3779b97f4a7c15ULL);
  }
};

class NodeCache {
 public:
  explicit NodeCache(std::size_t budget_bytes) : images_(budget_bytes) {}

  // The image (sharing its pixels), marked as most recently used, or an empty Mat.
  cv::Mat find(const ImageKey& key) {
    const cv::Mat* image = images_.find(key);
    return image ? *image : cv::Mat();
  }
  // Evicts least recently used entries until the new one fits. An image larger than the whole budget is not
  // kept. Users of an evicted image keep their own reference.
  void insert(const ImageKey& key, const cv::Mat& image) {
    images_.insert(key, image, image.total() * image.elemSize());
  }
  void clear() { images_.clear(); }

  std::size_t bytes() const { return images_.used(); }
  std::size_t budget() const { return images_.budget(); }
  std::size_t size() const { return images_.size(); }
  std::size_t peak_bytes() const { return images_.peak(); }

 private:
  LruMap<ImageKey, cv::Mat, ImageKeyHash> images_;
};

}  // namespace cgpip
