#include "cgpip/server/job_result.hpp"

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
  if (with_images) {
    r.dataset = store.load_dataset(id);
  } else {
    r.dataset.name = record->name;
    r.dataset.kind = store.dataset_kind(id);
  }
  return r;
}

}  // namespace cgpip
