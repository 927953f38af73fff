#include "cgpip/server/job_result.hpp"

#include "cgpip/genome/phenotype.hpp"
#include "cgpip/genome/program_cost.hpp"

namespace cgpip {

JobResult load_job_result(const JobStore& store, std::int64_t id, bool with_images) {
  const auto record = store.job(id);
  if (!record) throw StoreError("no job " + std::to_string(id));
  JobResult r;
  r.record = *record;
  r.settings = job_settings_from_json(record->settings);
  r.progress = store.progress(id);
  r.best = store.best(id);
  r.history = store.sync_history(id);
  if (r.settings.search.time_objective) r.front = bests_on_front(store.best_history(id));
  if (with_images) {
    r.dataset = store.load_dataset(id);
  } else {
    r.dataset.name = record->name;
    r.dataset.kind = store.dataset_kind(id);
  }
  return r;
}

ParetoFront front_of_bests(const std::vector<StoredBest>& bests) {
  ParetoFront front;
  for (const StoredBest& b : bests) {
    const Phenotype program = decode(b.genome);
    front.offer(FrontPoint{b.genome, b.fitness, estimated_program_ms(program), static_cast<int>(program.ops.size())});
  }
  return front;
}

std::vector<StoredBest> bests_on_front(const std::vector<StoredBest>& bests) {
  std::vector<StoredBest> out;
  const ParetoFront front = front_of_bests(bests);
  for (const FrontPoint& p : front.points())
    for (const StoredBest& b : bests)
      if (b.genome == p.genome && b.fitness == p.fitness) {
        out.push_back(b);
        break;
      }
  return out;
}

}  // namespace cgpip
