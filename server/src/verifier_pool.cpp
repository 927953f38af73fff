#include "cgpip/server/verifier_pool.hpp"

#include <algorithm>
#include <thread>

namespace cgpip {

VerifierPool::VerifierPool(std::span<const Sample> images, FitnessType type, EvaluatorOptions options,
                           std::size_t limit)
    : images_(images),
      type_(type),
      options_(options),
      limit_(limit ? limit : std::max(1u, std::thread::hardware_concurrency())) {
  // The job's cache budget is shared by its verifiers, so that a server with many cores does not hold many
  // times the memory per job; each keeps at least 8 MiB.
  options_.cache_bytes = std::max(options.cache_bytes / limit_, std::size_t{8} << 20);
  // The first one now: it checks the images, and a job whose images cannot be evaluated fails here.
  all_.push_back(std::make_unique<Evaluator>(images_, type_, options_));
  free_.push_back(all_.back().get());
  plane_count_ = all_.back()->plane_count();
}

VerifierPool::Lease VerifierPool::lease() {
  std::unique_lock lock(mutex_);
  returned_.wait(lock, [&] { return !free_.empty() || all_.size() < limit_; });
  if (free_.empty()) {
    all_.push_back(std::make_unique<Evaluator>(images_, type_, options_));
    free_.push_back(all_.back().get());
  }
  Evaluator* e = free_.back();
  free_.pop_back();
  return Lease(*this, *e);
}

void VerifierPool::give_back(Evaluator& evaluator) {
  {
    std::lock_guard lock(mutex_);
    free_.push_back(&evaluator);
  }
  returned_.notify_one();
}

std::size_t VerifierPool::made() const {
  std::lock_guard lock(mutex_);
  return all_.size();
}

}  // namespace cgpip
