#pragma once
// The fixed train/validation split of a folder without a validation/ subfolder.

#include <cstddef>
#include <vector>

namespace cgpip {

struct SplitIndices {
  std::vector<std::size_t> train, validation;  // indices into the name-sorted list, ascending
};

// Splits n name-sorted items into train_count + validation_count (0 for train_count means "all the others").
// Let m = train_count + validation_count. If m > n, all n items are used and both counts shrink in proportion
// (validation gets floor(validation_count * n / m), train the rest). The m' = min(m, n) used items are spread
// evenly over the list, idx_j = floor(j * n / m'), j = 0..m'-1, so that a split never takes all of one name group
// (such as magnetic_tile's defect types). Of these, validation takes the v items at positions
// j = floor((2k + 1) * m' / (2v)), k = 0..v-1, spread evenly; train takes the others. When both counts are equal
// this is exactly "even j train, odd j validation".
// With validation_count = 0 train takes the first train_count items (all if 0).
SplitIndices split_indices(std::size_t n, std::size_t train_count, std::size_t validation_count);

}  // namespace cgpip
