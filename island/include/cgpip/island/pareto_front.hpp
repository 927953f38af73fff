#pragma once
// The programs of a run that no other program beats in both quality and time (--objectives quality,time):
// an archive of every offspring's (fitness, estimated time), as the Pareto archived evolution strategy keeps
// beside its (1+1) search. The strategy itself still climbs on fitness; the archive is what a user picks from
// when a robot's frame budget matters more than the last point of MCC.

#include <cstddef>
#include <vector>

#include "cgpip/genome/genome.hpp"
#include "cgpip/island/individual.hpp"

namespace cgpip {

struct FrontPoint {
  Genome genome;
  double fitness = 1.0;     // on the samples it evolved on; lower is better
  double estimated_ms = 0;  // genome/program_cost.hpp, at 320x240
  int operations = 0;       // of the decoded program
};

class ParetoFront {
 public:
  static constexpr std::size_t kDefaultCapacity = 32;
  explicit ParetoFront(std::size_t capacity = kDefaultCapacity);

  // Keeps the individual when no kept point is at least as good in both objectives, and drops the points it
  // beats. Returns whether it was kept. Over capacity, the most crowded interior point goes, so the ends of
  // the front (the fastest program, the fittest) always stay.
  bool offer(const Individual& individual, double estimated_ms);
  bool offer(FrontPoint point);
  void merge(const ParetoFront& other);

  // Fastest first (so least fit first); no point dominates another.
  const std::vector<FrontPoint>& points() const { return points_; }
  std::size_t capacity() const { return capacity_; }

 private:
  bool dominated(double fitness, double ms) const;
  void insert(FrontPoint point);

  std::size_t capacity_;
  std::vector<FrontPoint> points_;
};

}  // namespace cgpip
