#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "cgpip/server/island_share.hpp"

using namespace cgpip;

namespace {

std::vector<IslandToShare> islands_of(const std::vector<double>& speeds, std::int64_t job = 0) {
  std::vector<IslandToShare> out;
  for (std::size_t k = 0; k < speeds.size(); ++k)
    out.push_back({std::string("i").append(std::to_string(k)), speeds[k], job, job});
  return out;
}

// Each job's total worth (island_worth) and number of islands under `share`.
struct Loads {
  std::map<std::int64_t, double> worth;
  std::map<std::int64_t, int> count;
};
Loads loads(const std::vector<IslandToShare>& islands, const std::map<std::string, std::int64_t>& share) {
  const std::vector<double> worth = island_worth(islands);
  Loads l;
  for (std::size_t k = 0; k < islands.size(); ++k) {
    l.worth[share.at(islands[k].id)] += worth[k];
    ++l.count[share.at(islands[k].id)];
  }
  return l;
}

}  // namespace

TEST_CASE("island share: a fast island is worth several slow ones") {
  const std::vector<std::int64_t> jobs{1, 2};
  // One island four times as fast as the others: by count the split would be 3 and 2, and one job would get
  // 6 of the 8 units of work; by speed the fast island works alone, and each job gets 4.
  const auto islands = islands_of({4, 1, 1, 1, 1});
  const auto share = share_islands(islands, jobs);
  const Loads l = loads(islands, share);
  CHECK(l.worth.at(1) == 4);
  CHECK(l.worth.at(2) == 4);
  CHECK(share.at("i0") != share.at("i1"));
  CHECK(l.count.at(share.at("i0")) == 1);
}

TEST_CASE("island share: with equal speeds the numbers per job differ by at most one, and nobody is idle") {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 500; ++trial) {
    const int n_islands = std::uniform_int_distribution<int>(1, 40)(rng);
    const int n_jobs = std::uniform_int_distribution<int>(1, 6)(rng);
    std::vector<std::int64_t> jobs;
    for (int j = 0; j < n_jobs; ++j) jobs.push_back(10 + j);
    // Each island starts on a random job, or none, as after joins and a job's end.
    auto islands = islands_of(std::vector<double>(static_cast<std::size_t>(n_islands), trial % 2 ? 0.0 : 1.3));
    for (auto& i : islands) i.job = i.reported = std::uniform_int_distribution<int>(0, n_jobs)(rng) ? jobs[0] : 0;
    const auto share = share_islands(islands, jobs);
    const Loads l = loads(islands, share);
    int most = 0, least = n_islands;
    for (const std::int64_t j : jobs) {
      const int c = l.count.count(j) ? l.count.at(j) : 0;
      most = std::max(most, c);
      least = std::min(least, c);
    }
    INFO(n_islands << " islands, " << n_jobs << " jobs");
    CHECK(most - least <= 1);
    for (const auto& [island, job] : share) CHECK(job != 0);
  }
}

TEST_CASE("island share: by any speeds, no job is left without an island, and the work is balanced") {
  std::mt19937 rng(11);
  std::lognormal_distribution<double> speed(0.0, 0.8);
  for (int trial = 0; trial < 500; ++trial) {
    const int n_islands = std::uniform_int_distribution<int>(1, 30)(rng);
    const int n_jobs = std::uniform_int_distribution<int>(1, 5)(rng);
    std::vector<std::int64_t> jobs;
    for (int j = 0; j < n_jobs; ++j) jobs.push_back(1 + j);
    std::vector<double> speeds;
    for (int k = 0; k < n_islands; ++k) speeds.push_back(speed(rng));
    auto islands = islands_of(speeds);
    for (auto& i : islands)
      i.job = i.reported = jobs[std::uniform_int_distribution<std::size_t>(0, jobs.size() - 1)(rng)];
    const auto share = share_islands(islands, jobs);
    const Loads l = loads(islands, share);
    const std::vector<double> worth = island_worth(islands);
    const double fastest = *std::max_element(worth.begin(), worth.end());
    double most = 0, least = 1e300;
    for (const std::int64_t j : jobs) {
      const double w = l.worth.count(j) ? l.worth.at(j) : 0.0;
      most = std::max(most, w);
      least = std::min(least, w);
      if (n_islands >= n_jobs) CHECK(l.count.count(j));
    }
    INFO(n_islands << " islands, " << n_jobs << " jobs");
    // Balanced to within what the islands' sizes allow: no two jobs differ by more than twice the fastest.
    if (n_islands >= 2 * n_jobs) CHECK(most - least <= 2 * fastest);
  }
}

TEST_CASE("island share: islands stay where they are while the share allows, and move when it does not") {
  const std::vector<std::int64_t> jobs{1, 2};
  auto islands = islands_of({1, 1, 1, 1}, 1);
  islands[2].job = islands[2].reported = 2;
  islands[3].job = islands[3].reported = 2;
  // Balanced already: nobody moves.
  auto share = share_islands(islands, jobs);
  for (const auto& i : islands) CHECK(share.at(i.id) == i.job);
  // Island i2 becomes three times as fast: job 2 holds 4 of the 6 units. Islands are kept in id order while
  // their job stays within half an island of its share (3), so i3 is the one that moves, and each job gets 3.
  islands[2].speed = 3;
  share = share_islands(islands, jobs);
  const Loads l = loads(islands, share);
  CHECK(l.worth.at(1) == 3);
  CHECK(l.worth.at(2) == 3);
  CHECK(share.at("i2") == 2);
  CHECK(share.at("i3") == 1);
  // A job that ends hands its islands to the others.
  share = share_islands(islands, std::vector<std::int64_t>{2});
  for (const auto& [island, job] : share) CHECK(job == 2);
  share = share_islands(islands, std::vector<std::int64_t>{});
  for (const auto& [island, job] : share) CHECK(job == 0);
}

TEST_CASE("island share: one island's claimed speed counts for at most ten times the median") {
  const auto islands = islands_of({1, 1, 1, 1000, 0});
  const std::vector<double> worth = island_worth(islands);
  CHECK(worth[3] == 10);  // the median of the measured speeds (1, 1, 1, 1000) is 1
  CHECK(worth[4] == 1);   // not measured: a typical island
  CHECK(island_worth(islands_of({0, 0})) == std::vector<double>{1, 1});
  // The liar gets a job to itself, but the other job keeps every honest island.
  const auto share = share_islands(islands, std::vector<std::int64_t>{1, 2});
  const auto liar = share.at("i3");
  for (const auto& [island, job] : share)
    if (island != "i3") CHECK(job != liar);
}
