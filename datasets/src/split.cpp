#include "cgpip/datasets/split.hpp"

#include <algorithm>

namespace cgpip {

SplitIndices split_indices(std::size_t n, std::size_t train_count, std::size_t validation_count) {
  SplitIndices split;
  if (validation_count == 0) {
    const std::size_t t = train_count == 0 ? n : std::min(train_count, n);
    for (std::size_t i = 0; i < t; ++i) split.train.push_back(i);
    return split;
  }
  if (train_count == 0) train_count = n > validation_count ? n - validation_count : 0;
  const std::size_t m = train_count + validation_count;
  const std::size_t used = std::min(m, n);
  const std::size_t v = m > n ? validation_count * n / m : validation_count;
  std::vector<bool> to_validation(used, false);
  for (std::size_t k = 0; k < v; ++k) to_validation[(2 * k + 1) * used / (2 * v)] = true;
  for (std::size_t j = 0; j < used; ++j) {
    const std::size_t index = j * n / used;
    (to_validation[j] ? split.validation : split.train).push_back(index);
  }
  return split;
}

}  // namespace cgpip
