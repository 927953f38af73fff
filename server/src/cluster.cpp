#include "cgpip/server/cluster.hpp"

#include <algorithm>
#include <sstream>

#include "cgpip/island/island_speed.hpp"
#include "cgpip/island/search_samples.hpp"
#include "cgpip/server/island_share.hpp"

namespace cgpip {

struct Cluster::Job {
  std::int64_t id = 0;
  std::string name;
  JobSettings settings;
  std::shared_ptr<const Dataset> dataset;
  std::shared_ptr<const SearchSamples> search;          // made from the dataset's training images
  std::shared_ptr<const std::vector<Sample>> training;  // points into search: what islands evolve on
  std::unique_ptr<JobCoordinator> coordinator;
  std::size_t saved_syncs = 0;  // history records already in the store
};

// What islands sync with. A job's coordinator goes away when the job ends, while an island may still
// be about to sync with it; the gate outlives it and answers "stop" from then on.
class Cluster::Gate : public Coordinator {
 public:
  Gate(const Cluster& cluster, std::int64_t id) : cluster_(cluster), id_(id) {}
  SyncReply sync(const SyncRequest& request) override {
    const std::shared_ptr<Job> job = cluster_.running(id_);
    if (!job) {
      SyncReply over;
      over.stop = true;
      return over;
    }
    return job->coordinator->sync(request);
  }

 private:
  const Cluster& cluster_;
  std::int64_t id_;
};

namespace {

double score_of(const Scores& s, FitnessType type) { return type == FitnessType::mcc ? s.mcc() : s.mean_abs_error; }

JobProgress progress_of(const JobSnapshot& s, FitnessType type) {
  JobProgress p;
  p.evaluations = s.evaluations;
  p.seconds = s.seconds;
  p.rejected_claims = s.rejected_claims;
  p.stop_reason = s.stop_reason;
  p.training_score = score_of(s.training, type);
  p.validation_score = score_of(s.validation, type);
  return p;
}

void check_dataset(const JobSettings& settings, const Dataset& dataset) {
  if (dataset.train.empty()) throw ClusterError("the dataset has no training images");
  if ((settings.fitness == FitnessType::mcc) != (dataset.kind == TargetKind::mask))
    throw ClusterError(std::string("fitness ") + std::string(to_string(settings.fitness)) +
                       " does not fit this dataset: mcc needs masks, mae needs target images");
  const std::size_t planes = dataset.train.front().planes.size();
  for (const auto* part : {&dataset.train, &dataset.validation})
    for (const Sample& s : *part)
      if (planes == 0 || s.planes.size() != planes || s.target.empty() || s.target.size() != s.planes.front().size())
        throw ClusterError("image " + s.name + " does not match the others (planes or target size)");
  // Only the training images: the fitness scores nothing else, and validation is reported in pixel MCC.
  if (settings.search.aggregate == MccAggregate::ap50)
    for (const Sample& s : dataset.train)
      if (s.instances.empty())
        throw ClusterError("the ap50 fitness needs instance labels for every training image, and " + s.name +
                           " has none. `cgpip train` reads them from the dataset's labels16/ folder; a cluster job's "
                           "images reach the server and its islands without them");
}

}  // namespace

Cluster::Cluster(JobStore& store, ClusterOptions options) : store_(store), options_(std::move(options)) {
  std::lock_guard lock(mutex_);
  for (const JobRecord& r : store_.jobs()) {
    if (has_ended(r.state)) continue;
    try {
      resume_locked(r);
    } catch (const std::exception& e) {
      // One job whose rows no longer load (a corrupt shard, a genome of another format, settings this build
      // refuses) must not keep the server and every other job down: it fails, saying why, and its rows stay.
      fail_unloadable_locked(r.id, e.what());
    }
  }
}

void Cluster::resume_locked(const JobRecord& r) {
  const JobSettings settings = job_settings_from_json(r.settings);
  const JobProgress progress = store_.progress(r.id);
  const std::optional<StoredBest> best = store_.best(r.id);
  start_job_locked(r.id, r.name, settings, store_.load_dataset(r.id), best, progress);
  std::ostringstream line;
  line << "job " << r.id << " (" << r.name << ") resumed after " << progress.evaluations << " evaluations";
  if (best) line << " from its stored best, fitness " << best->fitness;
  log(line.str());
}

void Cluster::fail_unloadable_locked(std::int64_t id, const std::string& why) {
  jobs_.erase(id);
  const std::string reason = "cannot resume: " + why;
  try {
    JobProgress progress = store_.progress(id);
    progress.stop_reason = reason;
    store_.save_progress(id, progress, {});
  } catch (const std::exception&) {
    // The progress row is what failed to load; the state and the log still say so.
  }
  store_.set_state(id, JobState::failed);
  log("job " + std::to_string(id) + " " + reason);
}

Cluster::~Cluster() = default;

void Cluster::log(const std::string& line) const {
  if (options_.log) options_.log(line);
}

std::shared_ptr<Cluster::Job> Cluster::running(std::int64_t id) const {
  std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  return it == jobs_.end() ? nullptr : it->second;
}

void Cluster::start_job_locked(std::int64_t id, const std::string& name, const JobSettings& settings, Dataset dataset,
                               const std::optional<StoredBest>& resume_best, const JobProgress& progress) {
  auto job = std::make_shared<Job>();
  job->id = id;
  job->name = name;
  job->settings = settings;
  auto data = std::make_shared<const Dataset>(std::move(dataset));
  auto search = std::make_shared<const SearchSamples>(search_samples(data->train, settings.search, settings.seed));
  job->training = std::shared_ptr<const std::vector<Sample>>(search, &search->evolution);
  job->search = search;
  job->dataset = data;
  job->coordinator = std::make_unique<JobCoordinator>(search->evolution, data->validation, settings.fitness,
                                                      settings.stop, search->selection, settings.search.aggregate);
  job->coordinator->resume(resume_best ? std::optional<Genome>(resume_best->genome) : std::nullopt,
                           progress.evaluations, progress.seconds, progress.rejected_claims);
  // Every accepted best is stored before the island hears of it, so a killed server loses none.
  JobCoordinator* coordinator = job->coordinator.get();
  // Syncs run concurrently, so their callbacks may come out of order: a snapshot older than the one stored last
  // is not stored over it.
  auto stored = std::make_shared<std::uint64_t>(0);
  coordinator->on_sync([this, id, coordinator, stored](const SyncRecord& record) {
    if (!record.improved) return;
    const JobSnapshot s = coordinator->snapshot();
    std::lock_guard lock(mutex_);
    if (s.adoptions <= *stored) return;
    store_.record_best(id, {s.best, s.training.fitness, s.evaluations_at_best, s.seconds_at_best});
    *stored = s.adoptions;
  });
  if (!gates_.count(id)) gates_.emplace(id, std::make_unique<Gate>(*this, id));
  store_.set_state(id, JobState::running);
  jobs_[id] = std::move(job);
  ++generation_;
  rebalance_locked();
}

std::int64_t Cluster::submit(const std::string& name, const JobSettings& settings, const Dataset& dataset,
                             std::optional<std::int64_t> seed_from) {
  check_dataset(settings, dataset);
  std::lock_guard lock(mutex_);
  std::optional<StoredBest> seed;
  if (seed_from) {
    seed = store_.best(*seed_from);
    if (!seed) throw ClusterError("job " + std::to_string(*seed_from) + " has no best individual to start from");
    if (const std::string why = validate(seed->genome); !why.empty())
      throw ClusterError("job " + std::to_string(*seed_from) + "'s best cannot be used: " + why);
    if (seed->genome.input_count != static_cast<int>(dataset.train.front().planes.size()))
      throw ClusterError("job " + std::to_string(*seed_from) + "'s best reads " +
                         std::to_string(seed->genome.input_count) + " planes, these images have " +
                         std::to_string(dataset.train.front().planes.size()));
  }
  const std::int64_t id = store_.create_job(name, to_json(settings), dataset, options_.store_images);
  start_job_locked(id, name, settings, dataset, seed, JobProgress{});
  if (seed) {
    // The seed is scored on the new images, and that score is the new job's first stored best.
    const JobSnapshot s = jobs_.at(id)->coordinator->snapshot();
    if (s.has_best) store_.record_best(id, {s.best, s.training.fitness, 0, 0});
  }
  log("job " + std::to_string(id) + " (" + name + ") submitted: " + std::to_string(dataset.train.size()) +
      " training, " + std::to_string(dataset.validation.size()) + " validation images" +
      (seed_from ? ", seeded from job " + std::to_string(*seed_from) : std::string()));
  return id;
}

void Cluster::save_locked(Job& job) {
  const JobSnapshot s = job.coordinator->snapshot();
  std::vector<SyncRecord> rows = job.coordinator->history_since(job.saved_syncs);
  store_.save_progress(job.id, progress_of(s, job.settings.fitness), rows);
  job.saved_syncs += rows.size();
}

void Cluster::finish_job_locked(Job& job, JobState state) {
  save_locked(job);
  store_.set_state(job.id, state);
  const JobSnapshot s = job.coordinator->snapshot();
  ended_[job.id] = s;
  std::ostringstream line;
  line << "job " << job.id << " (" << job.name << ") " << to_string(state) << ": " << s.stop_reason << "; best fitness "
       << s.training.fitness << " after " << s.evaluations << " evaluations";
  jobs_.erase(job.id);  // `job` dies here unless a sync still holds it
  ++generation_;
  rebalance_locked();
  log(line.str());
}

void Cluster::cancel(std::int64_t id, const std::string& reason) {
  std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) {
    const auto record = store_.job(id);
    if (!record) throw ClusterError("no job " + std::to_string(id));
    throw ClusterError("job " + std::to_string(id) + " is not running (" + std::string(to_string(record->state)) + ")");
  }
  const std::shared_ptr<Job> job = it->second;
  job->coordinator->cancel(reason);
  job->coordinator->check_stop();
  finish_job_locked(*job, JobState::cancelled);
}

void Cluster::tick() {
  std::lock_guard lock(mutex_);
  std::vector<std::shared_ptr<Job>> jobs;
  for (const auto& [id, job] : jobs_) jobs.push_back(job);
  for (const auto& job : jobs) {
    if (job->coordinator->check_stop())
      finish_job_locked(*job, JobState::done);
    else
      save_locked(*job);
  }
  const auto now = std::chrono::steady_clock::now();
  const auto timeout = std::chrono::duration<double>(options_.island_timeout_seconds);
  bool lost = false;
  for (auto it = islands_.begin(); it != islands_.end();) {
    if (now - it->second.last_seen > timeout) {
      log("island " + it->first + " silent for " + std::to_string(options_.island_timeout_seconds) +
          " s: taken for dead");
      it = islands_.erase(it);
      lost = true;
    } else {
      ++it;
    }
  }
  if (lost) {
    ++generation_;
    rebalance_locked();
  }
}

void Cluster::rebalance_locked() {
  std::vector<IslandToShare> islands;
  islands.reserve(islands_.size());
  for (const auto& [name, island] : islands_) islands.push_back({name, island.speed, island.job, island.reported_job});
  std::vector<std::int64_t> jobs;
  for (const auto& [id, job] : jobs_) jobs.push_back(id);  // ids grow: oldest first
  bool changed = false;
  for (const auto& [name, job] : share_islands(islands, jobs)) {
    IslandState& island = islands_.at(name);
    changed |= island.job != job;
    island.job = job;
  }
  if (changed) ++generation_;
}

void Cluster::report(const IslandHeartbeat& heartbeat) {
  if (heartbeat.island.empty()) return;
  std::lock_guard lock(mutex_);
  auto [it, fresh] = islands_.try_emplace(heartbeat.island);
  IslandState& island = it->second;
  const auto now = std::chrono::steady_clock::now();
  island.last_seen = now;
  // The rate between heartbeats at least a second apart, smoothed; a new job starts it again.
  if (heartbeat.job != island.reported_job || heartbeat.evaluations < island.evaluations || fresh) {
    island.rate = 0;
    island.evaluations = heartbeat.evaluations;
    island.rate_since = now;
  } else if (const double dt = std::chrono::duration<double>(now - island.rate_since).count(); dt >= 1.0) {
    const double rate = static_cast<double>(heartbeat.evaluations - island.evaluations) / dt;
    island.rate = island.rate > 0 ? 0.5 * island.rate + 0.5 * rate : rate;
    island.evaluations = heartbeat.evaluations;
    island.rate_since = now;
  }
  island.reported_job = heartbeat.job;
  // A new measurement moves nobody by itself: the next join, leave or job change shares by it.
  if (possible_island_speed(heartbeat.speed) && heartbeat.speed > 0) island.speed = heartbeat.speed;
  if (fresh) {
    log("island " + heartbeat.island + " joined");
    ++generation_;
    rebalance_locked();
  }
}

std::vector<Cluster::IslandView> Cluster::islands() const {
  std::lock_guard lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  std::vector<IslandView> out;
  out.reserve(islands_.size());
  for (const auto& [id, state] : islands_)
    out.push_back({id, state.reported_job, state.evaluations, state.rate,
                   std::chrono::duration<double>(now - state.last_seen).count(), state.speed});
  return out;
}

void Cluster::island_lost(const std::string& island) {
  std::lock_guard lock(mutex_);
  if (!islands_.erase(island)) return;
  ++generation_;
  log("island " + island + " lost");
  rebalance_locked();
}

std::optional<JobBrief> Cluster::assigned(const std::string& island) {
  std::lock_guard lock(mutex_);
  const auto it = islands_.find(island);
  if (it == islands_.end() || !it->second.job) return std::nullopt;
  const Job& job = *jobs_.at(it->second.job);
  JobBrief brief;
  brief.id = job.id;
  brief.fitness = job.settings.fitness;
  brief.graph_length = job.settings.graph_length;
  brief.sync_interval = job.settings.sync_interval;
  brief.seed = job.settings.seed;
  brief.search = job.settings.search;
  brief.training = job.training;
  return brief;
}

bool Cluster::still_assigned(const std::string& island, std::int64_t job) {
  std::lock_guard lock(mutex_);
  const auto it = islands_.find(island);
  return it != islands_.end() && it->second.job == job;
}

Coordinator& Cluster::coordinator(const std::string&, std::int64_t job) { return coordinator(job); }

Coordinator& Cluster::coordinator(std::int64_t job) {
  std::lock_guard lock(mutex_);
  auto& gate = gates_[job];
  if (!gate) gate = std::make_unique<Gate>(*this, job);
  return *gate;
}

Coordinator* Cluster::find_coordinator(std::int64_t job) {
  {
    std::lock_guard lock(mutex_);
    if (!gates_.count(job) && !store_.job(job)) return nullptr;
  }
  return &coordinator(job);
}

std::optional<JobSnapshot> Cluster::snapshot(std::int64_t id) const {
  if (const auto job = running(id)) return job->coordinator->snapshot();
  std::lock_guard lock(mutex_);
  const auto it = ended_.find(id);
  if (it == ended_.end()) return std::nullopt;
  return it->second;
}

std::vector<JobStatus> Cluster::status(std::optional<std::int64_t> only) const {
  std::lock_guard lock(mutex_);
  std::vector<JobRecord> records;
  if (only) {
    auto r = store_.job(*only);
    if (!r) throw ClusterError("no job " + std::to_string(*only));
    records.push_back(std::move(*r));
  } else {
    records = store_.jobs();
  }
  std::vector<JobStatus> out;
  out.reserve(records.size());
  for (JobRecord& r : records) {
    JobStatus j;
    j.id = r.id;
    j.name = std::move(r.name);
    j.state = r.state;
    j.settings = std::move(r.settings);
    j.shards = r.shards;
    const auto it = jobs_.find(r.id);
    JobProgress p = it != jobs_.end() ? progress_of(it->second->coordinator->snapshot(), it->second->settings.fitness)
                                      : store_.progress(r.id);
    if (const std::optional<StoredBest> best = store_.best(r.id)) j.best_fitness = best->fitness;
    j.evaluations = p.evaluations;
    j.seconds = p.seconds;
    j.training_score = p.training_score;
    j.validation_score = p.validation_score;
    j.rejected_claims = p.rejected_claims;
    j.stop_reason = std::move(p.stop_reason);
    for (const auto& [name, island] : islands_)
      if (island.job == r.id) j.islands.push_back(name);
    out.push_back(std::move(j));
  }
  return out;
}

void Cluster::refuse_without_images(std::int64_t job) const {
  if (!options_.store_images)
    throw ClusterError("job " + std::to_string(job) + "'s images are not stored: this cluster runs without them");
}

JobResult Cluster::result(std::int64_t job, bool with_images) const {
  std::lock_guard lock(mutex_);
  if (!store_.job(job)) throw ClusterError("no job " + std::to_string(job));
  if (with_images) refuse_without_images(job);
  return load_job_result(store_, job, with_images);
}

std::vector<EncodedShard> Cluster::shards(std::int64_t job) const {
  std::lock_guard lock(mutex_);
  if (!store_.job(job)) throw ClusterError("no job " + std::to_string(job));
  refuse_without_images(job);
  return store_.shards(job);
}

std::vector<Cluster::RunningJob> Cluster::running_jobs() const {
  std::lock_guard lock(mutex_);
  std::vector<RunningJob> out;
  for (const auto& [id, job] : jobs_) out.push_back({id, job->name, job->settings});
  return out;
}

std::map<std::string, std::int64_t> Cluster::assignments() const {
  std::lock_guard lock(mutex_);
  std::map<std::string, std::int64_t> out;
  for (const auto& [name, island] : islands_) out[name] = island.job;
  return out;
}

std::uint64_t Cluster::generation() const {
  std::lock_guard lock(mutex_);
  return generation_;
}

}  // namespace cgpip
