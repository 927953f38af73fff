#pragma once
// Evaluators of one job's training images for verifying claims, one per verification running at once. A claim is
// re-evaluated without holding the job's lock, so the claims of many islands are verified on as many cores; the
// evaluators are made as they are first needed, up to the limit, and then reused. Their results do not depend on
// which one runs a claim (cached and uncached evaluation agree bit for bit).

#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "cgpip/island/evaluator.hpp"

namespace cgpip {

class VerifierPool {
 public:
  // `limit`: the most verifications at once (0: one per hardware thread). `options.cache_bytes` is shared by
  // all of them (at least 8 MiB each).
  VerifierPool(std::span<const Sample> images, FitnessType type, EvaluatorOptions options, std::size_t limit = 0);

  // An evaluator for the lease's lifetime; waits while `limit` are out.
  class Lease {
   public:
    Lease(VerifierPool& pool, Evaluator& evaluator) : pool_(&pool), evaluator_(&evaluator) {}
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    ~Lease() { pool_->give_back(*evaluator_); }
    Evaluator& operator*() const { return *evaluator_; }
    Evaluator* operator->() const { return evaluator_; }

   private:
    VerifierPool* pool_;
    Evaluator* evaluator_;
  };
  Lease lease();

  int plane_count() const { return plane_count_; }
  std::size_t limit() const { return limit_; }
  std::size_t made() const;

 private:
  void give_back(Evaluator& evaluator);

  std::span<const Sample> images_;
  FitnessType type_;
  EvaluatorOptions options_;
  std::size_t limit_;
  int plane_count_;
  mutable std::mutex mutex_;
  std::condition_variable returned_;
  std::vector<std::unique_ptr<Evaluator>> all_;
  std::vector<Evaluator*> free_;
};

}  // namespace cgpip
