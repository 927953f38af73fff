#include <iostream>

#include "cgpip/genome/vote.hpp"
#include "cgpip/training/vote_jobs.hpp"
#include "cgpip/transport/cluster_messages.hpp"
#include "cgpip/transport/dds_control_client.hpp"
#include "commands.hpp"
#include "dds_options.hpp"
#include "job_options.hpp"

namespace cgpip {

namespace {

struct SubmitArgs {
  DatasetArgs dataset;
  JobArgs job;
  std::string name;
  std::optional<std::int64_t> seed_from;
  int vote = 1;
  double timeout = 30;
  DdsArgs dds;
};

void run(const SubmitArgs& args) {
  const Dataset dataset = load_dataset_args(args.dataset);
  JobSettings settings;
  settings.fitness = fitness_of(args.job, dataset);
  settings.stop = args.job.stop;
  settings.graph_length = args.job.graph_length;
  settings.seed = args.job.seed;
  settings.search = search_of(args.job);
  if (settings.search.aggregate == MccAggregate::ap50)
    throw UsageError(
        "--ap50-fitness: a job's images travel to the server and its islands without their instance "
        "labels; train an AP50 fitness with `cgpip train`");
  if (args.vote > 1 && settings.fitness != FitnessType::mcc)
    throw UsageError("--vote: a vote is of detectors (mcc); a filter (mae) makes no mask to vote with");
  if (args.vote > 1 && settings.search.time_objective)
    throw UsageError("--vote: a vote has no quality-against-time front; use --vote 1 with --objectives");
  if (settings.search.time_objective)
    std::cerr << "cgpip: --objectives quality,time: `cgpip results` writes the front of the job's accepted bests "
                 "(front.json); the islands' own archives of offspring stay with them (docs/generalisation.md)\n";
  DdsParticipant participant(args.dds);
  const auto timeout = std::chrono::milliseconds(static_cast<long>(args.timeout * 1000));
  transport::DdsControlClient client(participant.get(), timeout);
  if (!client.wait_for_server(timeout))
    throw std::runtime_error("no cgpip server found on DDS domain " + std::to_string(args.dds.domain) + " within " +
                             std::to_string(static_cast<int>(args.timeout)) + " s (" + transport::kNoServerHint + ")");
  const std::string name = args.name.empty() ? dataset.name : args.name;
  if (args.vote == 1) {
    const std::int64_t id = client.submit(name, settings, dataset, args.seed_from);
    std::cerr << "cgpip: submitted job " << id << "\n";
    std::cout << id << "\n";
    return;
  }
  std::string ids;
  for (int k = 0; k < args.vote; ++k) {
    try {
      const std::int64_t id = client.submit(vote_member_name(name, args.vote, k),
                                            vote_member_job(settings, args.vote, k), dataset, args.seed_from);
      ids += (k ? " " : "") + std::to_string(id);
    } catch (const std::exception& e) {
      if (k > 0)
        std::cerr << "cgpip: submitting member " << k + 1 << " of the vote failed; jobs " << ids
                  << " were submitted before it and run (`cgpip cancel` stops them)\n";
      throw;
    }
  }
  std::cerr << "cgpip: submitted jobs " << ids << ", the members of a vote of " << args.vote << "; `cgpip results "
            << ids << " --out DIR` writes the vote\n";
  std::cout << ids << "\n";
}

}  // namespace

void add_submit_command(CLI::App& app) {
  auto args = std::make_shared<SubmitArgs>();
  auto* cmd = app.add_subcommand("submit", "Send a dataset to the server as a new training job; prints the job id");
  cmd->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  add_dataset_options(*cmd, args->dataset);
  cmd->add_option("--name", args->name, "Job name (default: the dataset's)");
  add_job_options(*cmd, args->job);
  cmd->add_option("--seed-from", args->seed_from, "Start from this job's best individual (retrain with new images)");
  cmd->add_option("--vote", args->vote,
                  "Submit this many jobs, the members of a vote: each with a seed of its own and its share of "
                  "--max-evals (the time limit stays whole, as they run at once); prints their ids on one line, "
                  "which `cgpip results` takes to write the vote")
      ->capture_default_str()
      ->check(CLI::Range(1, kMaxVoters));
  cmd->add_option("--timeout", args->timeout, "Seconds to wait for the server")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  add_dds_options(*cmd, args->dds);
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
