#pragma once
// The coordinating server without its transport: jobs kept in the JobStore, one JobCoordinator per
// running job, the islands it knows and which job each one works on. It is a JobSource, so islands in
// this process call it directly (`cgpip train`); transport/ puts the same object behind Cyclone DDS
// (`cgpip server`). Thread-safe.
//
// Islands are shared fairly, by speed (island_share.hpp): each running job gets an equal share of what the
// live islands are worth, and an island stays on its job while that share allows. A job ends at its stop
// criteria or by cancel, and its islands move to other jobs at once.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cgpip/island/job_source.hpp"
#include "cgpip/server/job_coordinator.hpp"
#include "cgpip/server/job_result.hpp"
#include "cgpip/server/job_settings.hpp"
#include "cgpip/server/job_status.hpp"
#include "cgpip/server/job_store.hpp"

namespace cgpip {

class ClusterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ClusterOptions {
  // An island that has not reported for this long is taken for dead and its job goes on without it.
  double island_timeout_seconds = 5.0;
  std::function<void(const std::string&)> log;  // one line per event: job started, island lost, ...
  // Off: the jobs' images are not written to the store, and result() with images and shards() refuse. For a
  // cluster whose islands all run in this process and whose store dies with it (`cgpip train` without a
  // dashboard), where nothing reads them back: encoding them as PNG cost about 2% of a short run, per job.
  bool store_images = true;
};

class Cluster : public JobSource {
 public:
  // Resumes every queued or running job of the store from its stored best and counters.
  explicit Cluster(JobStore& store, ClusterOptions options = {});
  ~Cluster() override;

  // Stores the job and its dataset, and starts it. With `seed_from`, that job's best is the new job's
  // first best, scored on the new images.
  std::int64_t submit(const std::string& name, const JobSettings& settings, const Dataset& dataset,
                      std::optional<std::int64_t> seed_from = std::nullopt);
  void cancel(std::int64_t job, const std::string& reason = "cancelled");
  // Every job, oldest first, or one.
  std::vector<JobStatus> status(std::optional<std::int64_t> job = std::nullopt) const;
  JobResult result(std::int64_t job, bool with_images = true) const;
  // The job's shards as stored (PNG), for a transport that sends them on without decoding.
  std::vector<EncodedShard> shards(std::int64_t job) const;
  bool is_running(std::int64_t job) const { return running(job) != nullptr; }
  // The live state of a job that runs, or ran in this process; nullopt otherwise.
  std::optional<JobSnapshot> snapshot(std::int64_t job) const;

  // Ends jobs whose stop criteria are met, saves counters and history, forgets silent islands and
  // rebalances. Call it a few times a second.
  void tick();

  // The islands' side.
  void report(const IslandHeartbeat& heartbeat) override;
  void island_lost(const std::string& island);
  std::optional<JobBrief> assigned(const std::string& island) override;
  bool still_assigned(const std::string& island, std::int64_t job) override;
  Coordinator& coordinator(const std::string& island, std::int64_t job) override;
  Coordinator& coordinator(std::int64_t job);
  // The job's coordinator while it runs, else null; for the transport, which must not trust job ids.
  Coordinator* find_coordinator(std::int64_t job);

  // For a transport that publishes the server's state: running jobs, and the job of each live island.
  struct RunningJob {
    std::int64_t id = 0;
    std::string name;
    JobSettings settings;
  };
  std::vector<RunningJob> running_jobs() const;
  std::map<std::string, std::int64_t> assignments() const;
  // The live islands as their heartbeats tell, for a dashboard.
  struct IslandView {
    std::string id;
    std::int64_t job = 0;               // the job it reports working on; 0: idle
    std::uint64_t evaluations = 0;      // on that job
    double evaluations_per_second = 0;  // over its recent heartbeats
    double seconds_since_report = 0;
    double speed = 0;  // as it measured it (island_speed.hpp); 0: not measured
  };
  std::vector<IslandView> islands() const;
  // Grows whenever the running jobs, the islands or the assignments change, so a transport publishes
  // only then.
  std::uint64_t generation() const;
  JobStore& store() { return store_; }

 private:
  struct Job;
  class Gate;
  std::shared_ptr<Job> running(std::int64_t id) const;
  void resume_locked(const JobRecord& record);
  void fail_unloadable_locked(std::int64_t id, const std::string& why);
  void start_job_locked(std::int64_t id, const std::string& name, const JobSettings& settings, Dataset dataset,
                        const std::optional<StoredBest>& resume_best, const JobProgress& progress);
  void finish_job_locked(Job& job, JobState state);
  void save_locked(Job& job);
  void rebalance_locked();
  void log(const std::string& line) const;
  void refuse_without_images(std::int64_t job) const;

  JobStore& store_;
  ClusterOptions options_;
  mutable std::mutex mutex_;                           // guards everything below, and every use of store_
  std::map<std::int64_t, std::shared_ptr<Job>> jobs_;  // running jobs
  std::map<std::int64_t, JobSnapshot> ended_;          // final state of jobs that ended in this process
  // One per job ever synced with, never deleted: islands hold on to them across a job's end.
  std::map<std::int64_t, std::unique_ptr<Gate>> gates_;
  struct IslandState {
    std::int64_t job = 0;  // assigned
    std::int64_t reported_job = 0;
    std::chrono::steady_clock::time_point last_seen;
    std::uint64_t evaluations = 0;
    double rate = 0;                                   // evaluations per second, smoothed
    std::chrono::steady_clock::time_point rate_since;  // of `evaluations`
    double speed = 0;                                  // the last it reported
  };
  std::map<std::string, IslandState> islands_;
  std::uint64_t generation_ = 0;
};

}  // namespace cgpip
