#include "cgpip/training/vote_jobs.hpp"

#include <stdexcept>

#include <opencv2/core.hpp>

#include "cgpip/genome/vote.hpp"
#include "cgpip/training/run_training.hpp"

namespace cgpip {

namespace {

bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  if (a.empty()) return true;
  cv::Mat diff;
  cv::compare(a.reshape(1), b.reshape(1), diff, cv::CMP_NE);
  return cv::countNonZero(diff) == 0;
}

// Why `job`'s images are not `first`'s, or empty. A vote's members must have been scored on the same images, or
// the vote's scores would mean nothing.
std::string images_differ(const JobResult& first, const JobResult& job) {
  const std::string of =
      "job " + std::to_string(job.record.id) + "'s images differ from job " + std::to_string(first.record.id) + "'s: ";
  if (job.dataset.kind != first.dataset.kind) return of + "masks against target images";
  for (const bool validation : {false, true}) {
    const auto& a = validation ? first.dataset.validation : first.dataset.train;
    const auto& b = validation ? job.dataset.validation : job.dataset.train;
    const std::string part = validation ? "validation" : "training";
    if (a.size() != b.size())
      return of + std::to_string(b.size()) + " " + part + " images against " + std::to_string(a.size());
    for (std::size_t i = 0; i < a.size(); ++i)
      if (a[i].name != b[i].name || !same_pixels(a[i].frame, b[i].frame) || !same_pixels(a[i].target, b[i].target))
        return of + part + " image " + std::to_string(i + 1) + " (" + b[i].name + ")";
  }
  return {};
}

}  // namespace

JobSettings vote_member_job(const JobSettings& job, int members, int member) {
  JobSettings s = job;
  s.seed = vote_member_seed(job.seed, member);
  s.stop.max_evaluations = vote_member_budget(job.stop.max_evaluations, members, member);
  // A budget of 0 is none; a share of 0 from a budget smaller than the vote would be none too.
  if (job.stop.max_evaluations > 0 && s.stop.max_evaluations == 0) s.stop.max_evaluations = 1;
  return s;
}

std::string vote_member_name(const std::string& name, int members, int member) {
  return name + " (vote member " + std::to_string(member + 1) + " of " + std::to_string(members) + ")";
}

TrainingReport vote_job_report(const std::vector<JobResult>& jobs, int quorum,
                               const std::filesystem::path& images_root) {
  const int n = static_cast<int>(jobs.size());
  if (n < 2 || n > kMaxVoters)
    throw std::invalid_argument("a vote of " + std::to_string(n) + " jobs: a vote takes 2 to " +
                                std::to_string(kMaxVoters));
  if (quorum == 0) quorum = half_quorum(n);
  if (quorum < 1 || quorum > n)
    throw std::invalid_argument("quorum " + std::to_string(quorum) + " of a vote of " + std::to_string(n) + " jobs");
  for (std::size_t k = 0; k < jobs.size(); ++k)
    for (std::size_t i = 0; i < k; ++i)
      if (jobs[i].record.id == jobs[k].record.id)
        throw std::invalid_argument("job " + std::to_string(jobs[k].record.id) +
                                    " is given twice: a vote's members are different jobs");
  for (const JobResult& j : jobs) {
    const std::string job = "job " + std::to_string(j.record.id);
    if (!j.best) throw std::invalid_argument(job + " has no best individual yet");
    if (j.settings.fitness != FitnessType::mcc)
      throw std::invalid_argument(job + " trains a filter (mae), which makes no mask to vote with");
    if (const std::string why = images_differ(jobs.front(), j); !why.empty()) throw std::invalid_argument(why);
  }
  TrainingReport r = job_report(jobs.front(), images_root);
  r.quorum = quorum;
  // Submitted together (`cgpip submit --vote`), the jobs share the cluster's islands and run at once: the vote took
  // as long as its longest member, not as long as all of them.
  r.members_at_once = n;
  // The vote's budget is its members' together, as `cgpip train --vote` states its own; none if one had none.
  std::uint64_t budget = 0;
  for (const JobResult& j : jobs) {
    if (j.settings.stop.max_evaluations == 0) {
      budget = 0;
      break;
    }
    budget += j.settings.stop.max_evaluations;
  }
  r.settings.stop.max_evaluations = budget;
  r.vote.push_back({jobs.front().settings.seed, r.best, r.history});
  for (std::size_t k = 1; k < jobs.size(); ++k)
    r.vote.push_back({jobs[k].settings.seed, rescored_job(jobs[k], r.dataset), jobs[k].history});
  return r;
}

}  // namespace cgpip
