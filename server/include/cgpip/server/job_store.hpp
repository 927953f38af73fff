#pragma once
// The server's durable state in one SQLite file (WAL mode, so `sqlite3 jobs.db` can read it while the
// server runs): jobs with their settings, their dataset as shards (one PNG-encoded image and its target
// each), and every improvement of each job's best individual. A best is only ever replaced by a better
// one, inside a transaction, so a killed server loses no accepted best.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/genome/genome.hpp"
#include "cgpip/server/job_state.hpp"
#include "cgpip/server/sync_record.hpp"

struct sqlite3;

namespace cgpip {

class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct JobRecord {
  std::int64_t id = 0;
  std::string name;
  JobState state = JobState::queued;
  nlohmann::json settings;
  std::size_t shards = 0;
};

// A job's counters, saved as it runs so that a restarted server continues the budget and the clock.
struct JobProgress {
  std::uint64_t evaluations = 0;
  double seconds = 0;
  std::uint64_t rejected_claims = 0;
  std::string stop_reason;
  double training_score = 0, validation_score = 0;  // MCC (Type B) or mean absolute error (Type A) of the best
};

// One shard as stored: the encoded image and target, as the network carries them.
struct EncodedShard {
  std::int64_t index = 0;
  bool validation = false;
  std::string name;
  std::vector<unsigned char> image_png, target_png;
  // Empty when the image's input planes are its frame's 7 (frame_to_planes); else they are here (pack_planes):
  // the pages of a multi-page TIFF.
  std::vector<unsigned char> planes;
};

struct StoredBest {
  Genome genome;
  double fitness = 1.0;
  std::uint64_t evaluations = 0;
  double seconds = 0;
};

class JobStore {
 public:
  // The schema this code writes, kept in the file's PRAGMA user_version.
  static constexpr int kSchemaVersion = 3;

  // Opens or creates the database. An older schema is migrated to kSchemaVersion, in one
  // transaction; a newer one is a StoreError, and the file is left as it was.
  explicit JobStore(const std::filesystem::path& file);
  ~JobStore();
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  // Stores the job and its dataset (training and validation images with their targets) in one
  // transaction; returns the new job's id. Without `with_images` only the job is stored, for a store that nothing
  // reads the images back from (ClusterOptions::store_images).
  std::int64_t create_job(const std::string& name, const nlohmann::json& settings, const Dataset& dataset,
                          bool with_images = true);
  std::vector<JobRecord> jobs() const;
  std::optional<JobRecord> job(std::int64_t id) const;
  void set_state(std::int64_t id, JobState state);

  // The job's images rebuilt from its shards: frames, 7 planes and targets, as load_dataset gives them.
  Dataset load_dataset(std::int64_t id) const;
  std::vector<EncodedShard> shards(std::int64_t id) const;
  TargetKind dataset_kind(std::int64_t id) const;

  // Saves the counters and appends `new_syncs` to the job's sync history, in one transaction.
  void save_progress(std::int64_t id, const JobProgress& progress, const std::vector<SyncRecord>& new_syncs);
  JobProgress progress(std::int64_t id) const;
  std::vector<SyncRecord> sync_history(std::int64_t id) const;

  // Stores `best` when the job has no best yet or `best` is strictly better; returns whether it did.
  bool record_best(std::int64_t id, const StoredBest& best);
  std::optional<StoredBest> best(std::int64_t id) const;
  // Every accepted best of the job, oldest first.
  std::vector<StoredBest> best_history(std::int64_t id) const;

  const std::filesystem::path& file() const { return file_; }

  // Time spent in committed write transactions, for the server's metrics.
  struct WriteTiming {
    std::atomic<std::uint64_t> nanoseconds{0}, commits{0};
  };
  double write_seconds() const { return static_cast<double>(timing_.nanoseconds.load()) * 1e-9; }
  std::uint64_t write_commits() const { return timing_.commits.load(); }
  // This database's identity: a random number drawn when the database was made (or migrated to schema 2),
  // never 0. Job ids count from 1 in every database, so messages carry it beside a job id.
  std::uint64_t epoch() const { return epoch_; }

 private:
  sqlite3* db_ = nullptr;
  std::filesystem::path file_;
  WriteTiming timing_;
  std::uint64_t epoch_ = 0;
};

}  // namespace cgpip
