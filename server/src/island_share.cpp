#include "cgpip/server/island_share.hpp"

#include <algorithm>
#include <numeric>

namespace cgpip {

std::vector<double> island_worth(std::span<const IslandToShare> islands) {
  std::vector<double> measured;
  for (const IslandToShare& i : islands)
    if (i.speed > 0) measured.push_back(i.speed);
  if (measured.empty()) return std::vector<double>(islands.size(), 1.0);
  std::nth_element(measured.begin(), measured.begin() + static_cast<std::ptrdiff_t>(measured.size() / 2),
                   measured.end());
  const double median = measured[measured.size() / 2];
  std::vector<double> worth;
  worth.reserve(islands.size());
  for (const IslandToShare& i : islands)
    worth.push_back(i.speed > 0 ? std::clamp(i.speed, median / 10, median * 10) : median);
  return worth;
}

std::map<std::string, std::int64_t> share_islands(std::span<const IslandToShare> islands,
                                                  std::span<const std::int64_t> jobs) {
  std::map<std::string, std::int64_t> out;
  for (const IslandToShare& i : islands) out[i.id] = 0;
  if (jobs.empty() || islands.empty()) return out;
  const std::vector<double> worth = island_worth(islands);
  const double share = std::accumulate(worth.begin(), worth.end(), 0.0) / static_cast<double>(jobs.size());
  std::map<std::int64_t, double> load;
  std::map<std::int64_t, std::vector<std::size_t>> members;
  for (const std::int64_t j : jobs) load[j] = 0;

  // Islands in id order, so the outcome does not depend on the order of heartbeats.
  std::vector<std::size_t> order(islands.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return islands[a].id < islands[b].id; });
  const auto put = [&](std::size_t i, std::int64_t job) {
    load[job] += worth[i];
    members[job].push_back(i);
    out[islands[i].id] = job;
  };
  std::vector<std::size_t> free;
  for (const std::size_t i : order) {
    std::int64_t keep = 0;
    for (const std::int64_t candidate : {islands[i].job, islands[i].reported})
      if (!keep && load.count(candidate) && load[candidate] + worth[i] / 2 <= share * (1 + 1e-12)) keep = candidate;
    if (keep)
      put(i, keep);
    else
      free.push_back(i);
  }
  std::stable_sort(free.begin(), free.end(), [&](std::size_t a, std::size_t b) { return worth[a] > worth[b]; });
  for (const std::size_t i : free) {
    std::int64_t to = jobs.front();
    for (const std::int64_t j : jobs)
      if (share - load[j] > share - load[to]) to = j;
    put(i, to);
  }
  // The keeping rule may leave a job without an island while another holds several (a fast island kept on one
  // job, slow ones on another): each empty job takes the slowest island of the job that holds the most.
  for (const std::int64_t empty : jobs) {
    if (!members[empty].empty()) continue;
    std::int64_t from = 0;
    for (const std::int64_t j : jobs)
      if (members[j].size() >= 2 && (!from || members[j].size() > members[from].size())) from = j;
    if (!from) break;
    auto& m = members[from];
    const auto slowest =
        std::min_element(m.begin(), m.end(), [&](std::size_t a, std::size_t b) { return worth[a] < worth[b]; });
    const std::size_t i = *slowest;
    m.erase(slowest);
    load[from] -= worth[i];
    put(i, empty);
  }
  return out;
}

}  // namespace cgpip
