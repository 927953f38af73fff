#pragma once
// Which job each island works on when several jobs run: shared by speed, not by count. An island is worth its
// measured speed (island_speed.hpp), so a job with two slow islands and a job with one fast one may each get as
// much work done per second. Pure, so the rule can be tested apart from the cluster that applies it.
//
// Each job is owed the same share of the islands' total worth. An island stays on its job (as assigned, or as it
// says after a server restart) while that keeps the job within half the island's worth of its share, so islands
// move only when the balance needs it; the others go, fastest first, to the job furthest below its share (the
// oldest job on a tie). While there are at least as many islands as jobs, no job is left without one. With equal
// speeds the numbers per job differ by at most one, as in a split by count.

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace cgpip {

struct IslandToShare {
  std::string id;
  double speed = 0;           // as reported; 0: not measured
  std::int64_t job = 0;       // assigned now; 0: none
  std::int64_t reported = 0;  // the job it says it works on
};

// What an island counts for: its speed, bounded to [1/10, 10] times the median of the measured speeds so that
// one island's report cannot take a whole job's share; the median for an island not measured; 1 when none is.
std::vector<double> island_worth(std::span<const IslandToShare> islands);

// Island id -> job (0: idle, only when there are no jobs). `jobs`: the running jobs, oldest first.
std::map<std::string, std::int64_t> share_islands(std::span<const IslandToShare> islands,
                                                  std::span<const std::int64_t> jobs);

}  // namespace cgpip
