#include "cgpip/server/job_result.hpp"

namespace cgpip {

JobResult load_job_result(const JobStore& store, std::int64_t id) {
  const auto record = store.job(id);
  if (!record) throw StoreError("no job " + std::to_string(id));
  JobResult r;
  r.record = *record;
  r.settings = job_settings_from_json(record->settings);
  r.progress = store.progress(id);
  r.best = store.best(id);
  r.history = store.sync_history(id);
  r.dataset = store.load_dataset(id);
  return r;
}

}  // namespace cgpip
