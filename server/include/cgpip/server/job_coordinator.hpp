#pragma once
// The coordinator of one job: the thesis' server side of the sync. It holds the job's best individual,
// checks every claimed improvement by evaluating it on its own copy of the training images (an island
// is never trusted), scores each new best on the validation images, keeps a history of syncs and
// decides when the job stops. Thread-safe; local islands call it directly, and the distributed server
// puts the same object behind the network.

#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/island/coordinator.hpp"
#include "cgpip/island/evaluator.hpp"
#include "cgpip/server/stop_criteria.hpp"

namespace cgpip {

// A detector's scores on one image set, with the polarity chosen on the training images.
struct Scores {
  double fitness = 1.0;
  Confusion confusion;         // Type B, after inversion when the detector is inverted
  double mean_abs_error = 0;   // Type A
  double mcc() const { return confusion.mcc(); }
};

struct SyncRecord {
  double seconds = 0;
  std::uint64_t evaluations = 0;  // job total after this sync
  std::string island;
  double claimed_fitness = 1.0;
  double best_fitness = 1.0;
  double validation = 0;  // validation MCC (Type B) or mean absolute error (Type A) of the best
  bool improved = false;
};

struct JobSnapshot {
  bool has_best = false;
  Genome best;
  Scores training, validation;
  bool inverted = false;  // the detector marks the background; exported code inverts its threshold
  std::uint64_t evaluations = 0;
  std::uint64_t syncs = 0;
  std::uint64_t rejected_claims = 0;
  std::uint64_t evaluations_at_best = 0;
  double seconds = 0;
  double seconds_at_best = 0;
  bool stopped = false;
  std::string stop_reason;
};

class JobCoordinator : public Coordinator {
 public:
  JobCoordinator(std::span<const Sample> training, std::span<const Sample> validation, FitnessType type,
                 StopCriteria stop);

  SyncReply sync(const SyncRequest& request) override;

  // Stops the job at the next sync of each island.
  void cancel(const std::string& reason = "cancelled");
  JobSnapshot snapshot() const;
  std::vector<SyncRecord> history() const;
  // Called after each sync, under no lock, with that sync's record.
  void on_sync(std::function<void(const SyncRecord&)> callback) { on_sync_ = std::move(callback); }

  // The scores of any genome on this job's images, polarity chosen on the training images.
  Scores score_training(const Genome& genome, bool* inverted = nullptr);
  Scores score_validation(const Genome& genome, bool inverted);

 private:
  double elapsed() const;
  std::optional<std::string> stop_reason_locked() const;

  std::span<const Sample> training_, validation_;
  FitnessType type_;
  StopCriteria stop_;
  std::chrono::steady_clock::time_point start_;
  mutable std::mutex mutex_;
  Evaluator verifier_;
  std::optional<Evaluator> validator_;
  JobSnapshot state_;
  std::optional<std::string> cancelled_;
  std::vector<SyncRecord> history_;
  std::function<void(const SyncRecord&)> on_sync_;
};

}  // namespace cgpip
