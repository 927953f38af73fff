#include "cgpip/island/pareto_front.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace cgpip {

namespace {

// a is at least as good as b in both objectives (lower is better in each).
bool covers(double fa, double ma, double fb, double mb) { return fa <= fb && ma <= mb; }

}  // namespace

ParetoFront::ParetoFront(std::size_t capacity) : capacity_(capacity) {
  if (capacity_ < 2) throw std::invalid_argument("ParetoFront: the capacity must be at least 2 (both ends)");
}

bool ParetoFront::dominated(double fitness, double ms) const {
  // A point equal to a kept one in both is not new: the first found stays, so a run depends on its seed alone.
  return std::any_of(points_.begin(), points_.end(),
                     [&](const FrontPoint& p) { return covers(p.fitness, p.estimated_ms, fitness, ms); });
}

bool ParetoFront::offer(const Individual& individual, double estimated_ms) {
  if (dominated(individual.fitness(), estimated_ms)) return false;
  insert({individual.genome, individual.fitness(), estimated_ms, static_cast<int>(individual.program.ops.size())});
  return true;
}

bool ParetoFront::offer(FrontPoint point) {
  if (dominated(point.fitness, point.estimated_ms)) return false;
  insert(std::move(point));
  return true;
}

void ParetoFront::merge(const ParetoFront& other) {
  for (const FrontPoint& p : other.points()) offer(p);
}

void ParetoFront::insert(FrontPoint point) {
  std::erase_if(points_, [&](const FrontPoint& p) {
    return covers(point.fitness, point.estimated_ms, p.fitness, p.estimated_ms);
  });
  const auto at = std::upper_bound(points_.begin(), points_.end(), point.estimated_ms,
                                   [](double ms, const FrontPoint& p) { return ms < p.estimated_ms; });
  points_.insert(at, std::move(point));
  if (points_.size() <= capacity_) return;
  // The interior point whose neighbours are closest, each objective scaled by the front's extent.
  const double ms_range = std::max(points_.back().estimated_ms - points_.front().estimated_ms, 1e-12);
  const double fit_range = std::max(points_.front().fitness - points_.back().fitness, 1e-12);
  std::size_t drop = 1;
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i + 1 < points_.size(); ++i) {
    const double gap = (points_[i + 1].estimated_ms - points_[i - 1].estimated_ms) / ms_range +
                       (points_[i - 1].fitness - points_[i + 1].fitness) / fit_range;
    if (gap < least) least = gap, drop = i;
  }
  points_.erase(points_.begin() + static_cast<std::ptrdiff_t>(drop));
}

}  // namespace cgpip
