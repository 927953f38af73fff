#pragma once
// The coordinator of one job: the thesis' server side of the sync. It holds the job's best individual,
// checks every claimed improvement by evaluating it on its own copy of the training images (an island
// is never trusted), scores new bests on the validation images (at a rate, below), keeps a history of syncs
// and decides when the job stops. With selection images (search_settings.hpp), every new best is also scored
// on them, and what the job returns is the best that scored best there, not the last. Thread-safe; local
// islands call it directly, and the distributed server puts the same object behind the network.
//
// Validation at a rate: scoring a best on the validation images costs as many image evaluations as there are
// validation images (a `cgpip train` default holds out half of the folder, often ten times the training images),
// and a job finds a new best at nearly every sync early on. A new best is validated when at least
// (validation images / training images) / kValidationShare evaluations have passed since the last validated one
// was found, and so are always the first best and what the job returns when it stops. That keeps validation
// under 0.5% of the islands' evaluations, and depends only on evaluation counts, so one seed on one island
// still gives one history. The search never sees validation scores. The share is small because an island's
// evaluation costs far less than a validation: its cache, early rejection and the offspring that repeat their
// parent's program make it about a third of a full run, so at 2% validating took 8% of `cgpip train`'s time
// over a bare island (bench_evaluator --train-only), and at 0.5% 0-5% in four runs, within their noise.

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
#include "cgpip/server/claim_limit.hpp"
#include "cgpip/server/stop_criteria.hpp"
#include "cgpip/server/sync_record.hpp"
#include "cgpip/server/verifier_pool.hpp"

namespace cgpip {

struct JobSnapshot {
  bool has_best = false;
  // What the job returns. Without selection images, the evolution's best; with them, the one of the evolution's
  // successive bests that scored best on them.
  Genome best;
  // training: on the images the evolution ran on. validation: of the newest validated best, which is the returned
  // best once the job has stopped (JobCoordinator, "validation at a rate").
  Scores training, validation;
  Scores selection;                // on the held-out training images, when there are any
  double evolution_fitness = 1.0;  // the evolution's best fitness, which the stop criteria and islands see
  bool inverted = false;           // the detector marks the background; exported code inverts its threshold
  std::uint64_t evaluations = 0;
  std::uint64_t syncs = 0;
  // False fitness claims, genomes that are malformed or read other planes than the job's images, and evaluation
  // counts cut by the claim rule (claim_limit.hpp).
  std::uint64_t rejected_claims = 0;
  std::uint64_t clipped_claims = 0;  // of those, the evaluation counts cut
  std::uint64_t evaluations_at_best = 0;
  std::uint64_t adoptions = 0;                  // bests accepted so far: orders snapshots of one job
  std::uint64_t evaluations_at_validation = 0;  // when the best that `validation` scores was found
  double seconds = 0;
  double seconds_at_best = 0;
  double verification_seconds = 0;  // spent re-evaluating claimed improvements
  double validation_seconds = 0;    // spent scoring bests on the validation and selection images
  bool stopped = false;
  std::string stop_reason;
};

class JobCoordinator : public Coordinator {
 public:
  // `training`: the images the islands evolve on; `selection`: the held-out training images, or none.
  // `aggregate`: how the islands' fitness adds up the training images, which claims are checked against; the
  // validation and selection scores are always pooled, as the reports state them.
  JobCoordinator(std::span<const Sample> training, std::span<const Sample> validation, FitnessType type,
                 StopCriteria stop, std::span<const Sample> selection = {},
                 MccAggregate aggregate = MccAggregate::pooled);

  SyncReply sync(const SyncRequest& request) override;

  // Continues a job from its stored state (no best: counters only), e.g. after a server restart or from another job's best
  // (`--seed-from`): `best` becomes the best after it is scored here, and the counters and the clock
  // go on from `evaluations` and `seconds`.
  void resume(const std::optional<Genome>& best, std::uint64_t evaluations, double seconds,
              std::uint64_t rejected_claims = 0);
  // Stops the job at the next sync of each island.
  void cancel(const std::string& reason = "cancelled");
  // Applies the stop criteria now, also between syncs (a time limit passes while no island syncs);
  // returns whether the job has stopped.
  bool check_stop();
  JobSnapshot snapshot() const;
  std::vector<SyncRecord> history() const;
  // The records from index `from` on.
  std::vector<SyncRecord> history_since(std::size_t from) const;
  // Called after each sync, under no lock, with that sync's record.
  void on_sync(std::function<void(const SyncRecord&)> callback) { on_sync_ = std::move(callback); }

  // The scores of any genome on this job's images, polarity chosen on the training images.
  Scores score_training(const Genome& genome, bool* inverted = nullptr);
  Scores score_validation(const Genome& genome, bool inverted);

 private:
  double elapsed() const;
  std::optional<std::string> stop_reason_locked() const;
  // Why `genome` cannot run on this job's images, or empty.
  std::string unfit(const Genome& genome) const;
  // Makes `best`, measured as `truth`, the job's best, with its polarity and selection scores, and its validation
  // scores when they are due.
  void adopt_locked(const Genome& best, const Phenotype& program, const Evaluation& truth);
  void validate_locked();
  // `program`'s scores on the validation images (none without them).
  Scores validation_of_locked(const Phenotype& program, bool inverted);
  // Marks the job stopped for `reason` (once) and validates the best it stops with.
  void stop_locked(const std::string& reason);

  std::span<const Sample> training_, validation_, selection_;
  FitnessType type_;
  StopCriteria stop_;
  std::chrono::steady_clock::time_point start_;
  mutable std::mutex mutex_;
  VerifierPool verifiers_;
  std::optional<Evaluator> validator_;
  std::optional<Evaluator> selector_;
  std::uint64_t validation_interval_ = 0;  // evaluations between validated bests
  std::optional<Phenotype> unvalidated_;   // the evolution's best, when its validation is not yet due
  bool returned_validated_ = false;
  JobSnapshot state_;     // the evolution's best
  JobSnapshot returned_;  // with selection images: the best so far on them (only its best and scores are used)
  ClaimLimit claims_;
  std::optional<std::string> cancelled_;
  std::vector<SyncRecord> history_;
  std::function<void(const SyncRecord&)> on_sync_;
};

}  // namespace cgpip
