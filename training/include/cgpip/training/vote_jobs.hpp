#pragma once
// A vote trained on a cluster. `cgpip train --vote N` runs its members one after the other in this process; on a
// cluster each member is a job of its own (`cgpip submit --vote N`), and the jobs run side by side on the islands
// the server shares between them. `cgpip results` then writes the vote of their bests (`JOB...`), as
// `cgpip train` writes its own.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cgpip/server/job_result.hpp"
#include "cgpip/server/job_settings.hpp"
#include "cgpip/training/training_report.hpp"

namespace cgpip {

// Member k of a vote of `members` as a job: the seed vote_member_seed gives it, an equal share of the evaluation
// budget, and the rest of `job`. The time limit stays whole, since the members run at once and share the islands.
JobSettings vote_member_job(const JobSettings& job, int members, int member);
// "NAME (vote member 2 of 4)", as `cgpip train` names its members' jobs.
std::string vote_member_name(const std::string& name, int members, int member);

// The report of the vote of these jobs' bests at `quorum` (0: half of them, rounded up), as job_report makes one
// for a single job: the images (the first job's) are written once at `images_root`, each member's best is
// scored again on them, and the members are in the order given. Refused, naming the job: fewer than 2 or more
// than kMaxVoters jobs, one job given twice, a quorum out of 1..N, a job without a best, a filter (mae) job, and jobs whose images
// differ from the first's.
TrainingReport vote_job_report(const std::vector<JobResult>& jobs, int quorum,
                               const std::filesystem::path& images_root);

}  // namespace cgpip
