#include "cgpip/server/job_coordinator.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>

#include "cgpip/genome/phenotype.hpp"

namespace cgpip {

namespace {

// Claims are re-evaluated with the same code on the same images, so they agree to the last bit on one
// machine; the slack allows for OpenCV picking other SIMD paths on another CPU.
constexpr double kClaimTolerance = 1e-6;
constexpr std::size_t kVerifierCacheBytes = std::size_t{64} << 20;
// At most this share of the islands' evaluations goes to validating bests (job_coordinator.hpp).
constexpr double kValidationShare = 0.005;

}  // namespace

JobCoordinator::JobCoordinator(std::span<const Sample> training, std::span<const Sample> validation, FitnessType type,
                               StopCriteria stop, std::span<const Sample> selection, MccAggregate aggregate)
    : training_(training),
      validation_(validation),
      selection_(selection),
      type_(type),
      stop_(stop),
      start_(std::chrono::steady_clock::now()),
      verifiers_(training, type, EvaluatorOptions{.cache_bytes = kVerifierCacheBytes, .aggregate = aggregate}),
      claims_(start_) {
  if (!validation_.empty()) {
    validator_.emplace(validation_, type, EvaluatorOptions{true, kVerifierCacheBytes});
    validation_interval_ =
        static_cast<std::uint64_t>(static_cast<double>(validation_.size()) /
                                   static_cast<double>(std::max<std::size_t>(1, training_.size())) / kValidationShare);
  }
  if (!selection_.empty()) selector_.emplace(selection_, type, EvaluatorOptions{true, kVerifierCacheBytes});
}

double JobCoordinator::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string JobCoordinator::unfit(const Genome& genome) const {
  std::string why = validate(genome);
  if (why.empty() && genome.input_count != verifiers_.plane_count())
    why = "it reads " + std::to_string(genome.input_count) + " input planes, the job's images have " +
          std::to_string(verifiers_.plane_count());
  return why;
}

Scores JobCoordinator::score_training(const Genome& genome, bool* inverted) {
  const Evaluation e = verifiers_.lease()->evaluate(decode(genome));
  const bool flip = type_ == FitnessType::mcc && e.confusion.mcc() < 0;
  if (inverted) *inverted = flip;
  return scores_of(e, flip);
}

Scores JobCoordinator::score_validation(const Genome& genome, bool inverted) {
  std::lock_guard lock(mutex_);
  return validation_of_locked(decode(genome), inverted);
}

Scores JobCoordinator::validation_of_locked(const Phenotype& program, bool inverted) {
  if (!validator_) return {};
  const auto t0 = std::chrono::steady_clock::now();
  const Scores s = held_out_scores_of(validator_->evaluate(program), type_, inverted);
  state_.validation_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

void JobCoordinator::adopt_locked(const Genome& best, const Phenotype& program, const Evaluation& truth) {
  const bool flip = type_ == FitnessType::mcc && truth.confusion.mcc() < 0;
  // A best adopted after the job stopped (another island's last claim) is what the job returns: validated now.
  const bool due = !state_.has_best || state_.stopped ||
                   state_.evaluations_at_best >= state_.evaluations_at_validation + validation_interval_;
  state_.has_best = true;
  ++state_.adoptions;
  state_.best = best;
  state_.inverted = flip;
  state_.training = scores_of(truth, flip);
  state_.evolution_fitness = state_.training.fitness;
  unvalidated_ = program;
  if (due) validate_locked();
  if (!selector_) return;
  const auto t0 = std::chrono::steady_clock::now();
  state_.selection = held_out_scores_of(selector_->evaluate(program), type_, flip);
  state_.validation_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Ties go to the newer best, which is the fitter on the evolution's images.
  if (!returned_.has_best || state_.selection.fitness <= returned_.selection.fitness) {
    returned_ = state_;
    returned_validated_ = !unvalidated_;
  }
}

void JobCoordinator::validate_locked() {
  if (!unvalidated_) return;
  state_.validation = validation_of_locked(*unvalidated_, state_.inverted);
  state_.evaluations_at_validation = state_.evaluations_at_best;
  unvalidated_.reset();
}

void JobCoordinator::stop_locked(const std::string& reason) {
  if (state_.stopped) return;
  state_.stopped = true;
  state_.stop_reason = reason;
  // What the job returns is validated, whichever of its bests it is.
  validate_locked();
  if (returned_.has_best && !returned_validated_) {
    if (validator_) returned_.validation = validation_of_locked(decode(returned_.best), returned_.inverted);
    returned_.evaluations_at_validation = returned_.evaluations_at_best;
    returned_validated_ = true;
  }
}

std::optional<std::string> JobCoordinator::stop_reason_locked() const {
  if (cancelled_) return cancelled_;
  if (state_.has_best && state_.training.fitness <= stop_.target_fitness) return std::string("target fitness reached");
  if (stop_.max_evaluations && state_.evaluations >= stop_.max_evaluations)
    return std::string("evaluation budget spent");
  if (stop_.time_limit_seconds > 0 && elapsed() >= stop_.time_limit_seconds) return std::string("time limit reached");
  return std::nullopt;
}

// In three steps, so that no lock is held while a claim is verified: count and decide under the lock, verify
// with an evaluator of the pool, then adopt under the lock if the claim is still better than the job's best,
// which may have improved meanwhile. Accepted bests are therefore strictly better, one after the other.
SyncReply JobCoordinator::sync(const SyncRequest& request) {
  SyncReply reply;
  SyncRecord record;
  std::optional<Phenotype> to_verify;
  {
    std::lock_guard lock(mutex_);
    const std::uint64_t counted =
        claims_.admit(request.island, request.new_evaluations, std::chrono::steady_clock::now());
    if (counted < request.new_evaluations) {
      ++state_.rejected_claims;
      state_.clipped_claims = claims_.clipped();
      std::cerr << "cgpip: " << request.island << " claimed " << request.new_evaluations
                << " evaluations since its last sync, more than it can have run; counted " << counted << "\n";
    }
    // Saturating: the budget check compares against this counter, which must never wrap.
    state_.evaluations += std::min(counted, UINT64_MAX - state_.evaluations);
    ++state_.syncs;
    const bool better_claim = !state_.has_best || request.fitness < state_.training.fitness;
    const std::string why_unfit = better_claim ? unfit(request.best) : std::string();
    if (better_claim && why_unfit.empty()) {
      to_verify = decode(request.best);
    } else if (better_claim) {
      ++state_.rejected_claims;
      reply.refused_claim = true;
      std::cerr << "cgpip: rejected a genome from " << request.island << ": " << why_unfit << "\n";
    }
  }
  std::optional<Evaluation> truth;
  double verify_seconds = 0;
  if (to_verify) {
    const VerifierPool::Lease verifier = verifiers_.lease();
    const auto t0 = std::chrono::steady_clock::now();
    truth = verifier->evaluate(*to_verify);
    verify_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  {
    std::lock_guard lock(mutex_);
    state_.verification_seconds += verify_seconds;
    if (truth && truth->fitness > request.fitness + kClaimTolerance) {
      ++state_.rejected_claims;
      reply.refused_claim = true;
      std::cerr << "cgpip: rejected a false fitness claim from " << request.island << ": claimed " << request.fitness
                << ", measured " << truth->fitness << "\n";
    } else if (truth && (!state_.has_best || truth->fitness < state_.training.fitness)) {
      state_.evaluations_at_best = state_.evaluations;
      state_.seconds_at_best = elapsed();
      adopt_locked(request.best, *to_verify, *truth);
      record.improved = true;
    }
    if (state_.has_best && state_.training.fitness < request.fitness) {
      reply.better = state_.best;
      reply.better_fitness = state_.training.fitness;
    }
    const auto reason = stop_reason_locked();
    if (reason) {
      reply.stop = true;
      stop_locked(*reason);
    }
    state_.seconds = elapsed();
    record.seconds = state_.seconds;
    record.evaluations = state_.evaluations;
    record.island = request.island;
    record.claimed_fitness = request.fitness;
    record.best_fitness = state_.training.fitness;
    record.validation = type_ == FitnessType::mcc ? state_.validation.mcc() : state_.validation.mean_abs_error;
    history_.push_back(record);
  }
  if (on_sync_) on_sync_(record);
  return reply;
}

void JobCoordinator::resume(const std::optional<Genome>& best, std::uint64_t evaluations, double seconds,
                            std::uint64_t rejected_claims) {
  std::lock_guard lock(mutex_);
  start_ = std::chrono::steady_clock::now() -
           std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
  state_.evaluations = evaluations;
  state_.rejected_claims = rejected_claims;
  if (!best) return;
  if (const std::string why = unfit(*best); !why.empty()) throw std::invalid_argument("the stored best: " + why);
  const Phenotype program = decode(*best);
  const Evaluation truth = verifiers_.lease()->evaluate(program);
  state_.evaluations_at_best = evaluations;
  state_.seconds_at_best = seconds;
  adopt_locked(*best, program, truth);
}

bool JobCoordinator::check_stop() {
  std::lock_guard lock(mutex_);
  if (!state_.stopped) {
    if (const auto reason = stop_reason_locked()) stop_locked(*reason);
  }
  return state_.stopped;
}

std::vector<SyncRecord> JobCoordinator::history_since(std::size_t from) const {
  std::lock_guard lock(mutex_);
  if (from >= history_.size()) return {};
  return {history_.begin() + static_cast<std::ptrdiff_t>(from), history_.end()};
}

void JobCoordinator::cancel(const std::string& reason) {
  std::lock_guard lock(mutex_);
  if (!cancelled_) cancelled_ = reason;
}

JobSnapshot JobCoordinator::snapshot() const {
  std::lock_guard lock(mutex_);
  JobSnapshot s = state_;
  if (returned_.has_best) {
    s.best = returned_.best;
    s.inverted = returned_.inverted;
    s.training = returned_.training;
    s.validation = returned_.validation;
    s.selection = returned_.selection;
    s.evaluations_at_best = returned_.evaluations_at_best;
    s.evaluations_at_validation = returned_.evaluations_at_validation;
    s.seconds_at_best = returned_.seconds_at_best;
  }
  s.seconds = elapsed();
  return s;
}

std::vector<SyncRecord> JobCoordinator::history() const {
  std::lock_guard lock(mutex_);
  return history_;
}

}  // namespace cgpip
