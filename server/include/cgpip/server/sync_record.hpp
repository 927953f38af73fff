#pragma once
// The history of a job, one record per sync, as the store keeps it and history.csv shows it.

#include <cstdint>
#include <string>

namespace cgpip {

// One sync of one island with a job: a row of history.csv and of the store's syncs table.
struct SyncRecord {
  double seconds = 0;
  std::uint64_t evaluations = 0;  // job total after this sync
  std::string island;
  double claimed_fitness = 1.0;
  double best_fitness = 1.0;
  double validation = 0;  // validation MCC (Type B) or mean absolute error (Type A) of the best
  bool improved = false;
};

}  // namespace cgpip
