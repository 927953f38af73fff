#include "cgpip/training/run_training.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "cgpip/genome/rng.hpp"
#include "cgpip/genome/vote.hpp"

#include "cgpip/island/island_pool.hpp"
#include "cgpip/server/cluster.hpp"
#include "cgpip/training/vote_jobs.hpp"

namespace cgpip {

namespace {

std::string clock_text(double seconds) {
  const auto s = static_cast<long>(seconds);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

std::string progress_line(const JobSnapshot& s, FitnessType type, double rate) {
  std::ostringstream o;
  o << "evals " << s.evaluations << "  " << std::fixed << std::setprecision(0) << rate << "/s  best "
    << std::setprecision(4) << s.training.fitness;
  if (type == FitnessType::mcc)
    o << "  train MCC " << std::setprecision(3) << s.training.mcc() << "  val MCC " << s.validation.mcc();
  else
    o << "  val MAE " << std::setprecision(3) << s.validation.mean_abs_error;
  o << "  " << clock_text(s.seconds);
  return o.str();
}

}  // namespace

std::uint64_t vote_member_seed(std::uint64_t seed, int member) {
  // 31 bits: readable in the summary, and stored as a signed integer by the job store.
  return member == 0 ? seed : Rng::derive(seed, static_cast<std::uint64_t>(member)).next() >> 33;
}

std::uint64_t vote_member_budget(std::uint64_t total, int members, int member) {
  const auto n = static_cast<std::uint64_t>(members), k = static_cast<std::uint64_t>(member);
  return total / n + (k < total % n ? 1 : 0);
}

Vote vote_of_bests(const std::vector<const JobSnapshot*>& members, int quorum, FitnessType type) {
  Vote v;
  v.quorum = quorum;
  for (const JobSnapshot* m : members) v.members.push_back(Detector{m->best, type, m->inverted});
  return v;
}

JobSnapshot vote_totals(const std::vector<const JobSnapshot*>& members, int at_once) {
  const std::size_t group = static_cast<std::size_t>(std::max(1, at_once));
  JobSnapshot t = *members.front();
  t.evaluations = t.evaluations_at_best = t.syncs = t.rejected_claims = 0;
  t.seconds = t.seconds_at_best = 0;
  // The groups' times add up, each group's its longest member's; the last group's last improvement is its latest.
  double group_start = 0, group_seconds = 0, group_at_best = 0;
  std::uint64_t evaluations_before_group = 0, group_evaluations_at_best = 0;
  for (std::size_t k = 0; k < members.size(); ++k) {
    const JobSnapshot* m = members[k];
    if (k % group == 0) {
      group_start += group_seconds;
      group_seconds = group_at_best = 0;
      evaluations_before_group = t.evaluations;
      group_evaluations_at_best = 0;
    }
    group_seconds = std::max(group_seconds, m->seconds);
    group_at_best = std::max(group_at_best, m->seconds_at_best);
    group_evaluations_at_best += m->evaluations_at_best;
    t.evaluations += m->evaluations;
    t.syncs += m->syncs;
    t.rejected_claims += m->rejected_claims;
    t.stop_reason = m->stop_reason;
  }
  t.seconds = group_start + group_seconds;
  t.seconds_at_best = group_start + group_at_best;
  t.evaluations_at_best = evaluations_before_group + group_evaluations_at_best;
  return t;
}

Vote trained_vote(const TrainResult& r) {
  if (r.vote.empty()) return Vote::of(Detector{r.best.best, r.fitness, r.best.inverted});
  std::vector<const JobSnapshot*> members;
  for (const TrainResult& m : r.vote) members.push_back(&m.best);
  return vote_of_bests(members, r.quorum, r.fitness);
}

namespace {

// One search as a job of `cluster`, with the local islands, until the job ends. The first job given an observer
// slot that is still empty starts the observer (settings.observe), which the caller keeps until the run is over.
TrainResult run_job(Cluster& cluster, JobStore& store, const std::string& name, const Dataset& dataset,
                    const TrainSettings& settings, const std::atomic<bool>& stop, std::shared_ptr<void>& observer);

// The same server and island code as `cgpip server` and `cgpip island`, joined by function calls instead of DDS,
// and with the store in memory; a vote's members are its jobs one after the other, so that a dashboard of the
// run shows them all. The store holds the images only when something observes the run (the dashboard draws the
// best's masks from them).
ClusterOptions local_options(const TrainSettings& settings) {
  ClusterOptions o;
  o.store_images = static_cast<bool>(settings.observe);
  return o;
}

struct LocalCluster {
  explicit LocalCluster(const TrainSettings& settings) : cluster(store, local_options(settings)) {}
  JobStore store{":memory:"};
  Cluster cluster;
  std::shared_ptr<void> observer;
  ~LocalCluster() { observer.reset(); }  // let go of what observes the cluster before the cluster
};

TrainResult run_vote(const Dataset& dataset, const TrainSettings& settings, const std::atomic<bool>& stop) {
  LocalCluster local(settings);
  TrainResult result;
  result.quorum = settings.quorum > 0 ? settings.quorum : half_quorum(settings.vote);
  if (result.quorum > settings.vote)
    throw std::invalid_argument("quorum " + std::to_string(settings.quorum) + " of a vote of " +
                                std::to_string(settings.vote));
  // What a member that reached the target leaves unspent goes to the members after it; what it overshot is not
  // taken from them. A budget of 0 is no limit.
  std::uint64_t evaluations_left = settings.stop.max_evaluations;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < settings.vote && !stop.load(); ++k) {
    TrainSettings member = settings;
    member.vote = 1;
    member.seed = vote_member_seed(settings.seed, k);
    const int members_left = settings.vote - k;
    member.stop.max_evaluations = vote_member_budget(evaluations_left, members_left, 0);
    if (settings.stop.time_limit_seconds > 0) {
      const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      member.stop.time_limit_seconds = std::max(0.001, (settings.stop.time_limit_seconds - spent) / members_left);
    }
    if (settings.progress)
      std::cerr << "cgpip: vote member " << k + 1 << " of " << settings.vote << ": seed " << member.seed << ", "
                << describe_limits(member.stop) << "\n";
    result.vote.push_back(run_job(local.cluster, local.store, vote_member_name(dataset.name, settings.vote, k), dataset,
                                  member, stop, local.observer));
    // Charged at most its share: islands overshoot a budget by up to a sync each (with 8 islands, 320 evaluations
    // of a member's 1,000), and charging that would leave each member after it less than the one before.
    const std::uint64_t charged = std::min(result.vote.back().best.evaluations, member.stop.max_evaluations);
    if (evaluations_left > 0) evaluations_left -= std::min(evaluations_left, charged);
    if (settings.stop.max_evaluations > 0 && evaluations_left == 0 && k + 1 < settings.vote) {
      // Islands overshoot a budget by up to a sync's evaluations, and a budget of 0 would be no limit: the
      // members still to come get one evaluation each, which ends them at their first sync.
      evaluations_left = settings.vote - k - 1;
    }
  }
  // A stop before the second member leaves one detector; otherwise the vote of those trained, at its quorum.
  if (result.vote.size() == 1) return std::move(result.vote.front());
  const int trained = static_cast<int>(result.vote.size());
  if (trained < settings.vote) result.quorum = half_quorum(trained);
  TrainResult& first = result.vote.front();
  result.best = first.best;
  result.history = first.history;
  result.bests = first.bests;
  result.fitness = first.fitness;
  // The islands' counters over the whole run: every member's work, and the largest cache any member held, since
  // one member's islands end before the next one's start.
  result.islands = first.islands;
  for (std::size_t k = 1; k < result.vote.size(); ++k) {
    const IslandPoolReport& m = result.vote[k].islands;
    add_counters(result.islands.stats, m.stats);
    result.islands.runs.insert(result.islands.runs.end(), m.runs.begin(), m.runs.end());
    result.islands.peak_cache_bytes = std::max(result.islands.peak_cache_bytes, m.peak_cache_bytes);
  }
  return result;
}

}  // namespace

TrainResult run_training(const Dataset& dataset, const TrainSettings& settings, const std::atomic<bool>& stop) {
  if (settings.vote < 1 || settings.vote > kMaxVoters)
    throw std::invalid_argument("a vote of " + std::to_string(settings.vote) + " detectors (1.." +
                                std::to_string(kMaxVoters) + ")");
  if (settings.vote > 1) {
    if (settings.fitness.value_or(dataset.kind == TargetKind::mask ? FitnessType::mcc : FitnessType::mae) !=
        FitnessType::mcc)
      throw std::invalid_argument("a vote is of detectors (mcc): a filter (mae) makes no mask to vote with");
    if (settings.search.time_objective)
      throw std::invalid_argument("a vote has no quality-against-time front: use --vote 1 with --objectives");
    return run_vote(dataset, settings, stop);
  }
  LocalCluster local(settings);
  return run_job(local.cluster, local.store, dataset.name, dataset, settings, stop, local.observer);
}

namespace {

TrainResult run_job(Cluster& cluster, JobStore& store, const std::string& name, const Dataset& dataset,
                    const TrainSettings& settings, const std::atomic<bool>& stop, std::shared_ptr<void>& observer) {
  TrainResult result;
  result.fitness = settings.fitness.value_or(dataset.kind == TargetKind::mask ? FitnessType::mcc : FitnessType::mae);
  JobSettings job;
  job.fitness = result.fitness;
  job.graph_length = settings.graph_length;
  job.seed = settings.seed;
  job.search = settings.search;
  job.stop = settings.stop;
  const std::int64_t id = cluster.submit(name, job, dataset);
  if (!observer && settings.observe) observer = settings.observe(cluster);

  IslandPoolSettings pool;
  pool.islands = settings.islands;
  pool.evaluator.cache = settings.cache_mb > 0;
  pool.early_rejection = settings.early_rejection;
  pool.evaluator.cache_bytes = cache_bytes_per_island(settings.cache_mb, settings.islands);
  std::atomic<bool> stop_islands{false};
  std::exception_ptr failure;
  IslandPoolReport islands;
  std::thread runner([&] {
    try {
      islands = run_island_pool(cluster, pool, stop_islands);
    } catch (...) {
      failure = std::current_exception();
    }
  });

  bool interrupted = false;
  const bool tty = isatty(STDERR_FILENO);
  auto last_print = std::chrono::steady_clock::now();
  std::uint64_t last_evals = 0;
  double last_seconds = 0;
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    // A stopped run ends as a cancelled job, so its best so far is scored and written like any other.
    if (!interrupted && stop.load(std::memory_order_relaxed)) {
      interrupted = true;
      try {
        cluster.cancel(id, "interrupted");
      } catch (const ClusterError&) {}  // it ended meanwhile
    }
    cluster.tick();
    if (!cluster.is_running(id) || failure) break;
    const std::optional<JobSnapshot> s = cluster.snapshot(id);
    const auto now = std::chrono::steady_clock::now();
    if (!s || !settings.progress || now - last_print < std::chrono::milliseconds(tty ? 500 : 5000)) continue;
    const double dt = s->seconds - last_seconds;
    const double rate = dt > 0 ? static_cast<double>(s->evaluations - last_evals) / dt : 0;
    last_evals = s->evaluations, last_seconds = s->seconds, last_print = now;
    std::cerr << (tty ? "\r\033[K" : "") << progress_line(*s, result.fitness, rate) << (tty ? "" : "\n") << std::flush;
  }
  stop_islands = true;
  runner.join();
  if (failure) std::rethrow_exception(failure);
  result.best = *cluster.snapshot(id);
  result.history = store.sync_history(id);
  result.bests = store.best_history(id);
  result.islands = std::move(islands);
  if (settings.progress) {
    const double rate =
        result.best.seconds > 0 ? static_cast<double>(result.best.evaluations) / result.best.seconds : 0;
    std::cerr << (tty ? "\r\033[K" : "") << progress_line(result.best, result.fitness, rate) << "  ("
              << result.best.stop_reason << ")\n";
  }
  return result;
}

}  // namespace

}  // namespace cgpip
