#include <iostream>

#include "cgpip/genome/vote.hpp"
#include "cgpip/training/training_report.hpp"
#include "cgpip/training/vote_jobs.hpp"
#include "cgpip/training/write_report.hpp"
#include "cgpip/transport/dds_control_client.hpp"
#include "commands.hpp"
#include "dds_options.hpp"

namespace cgpip {

namespace {

struct ResultsArgs {
  std::vector<std::int64_t> jobs;
  int quorum = 0;
  std::string out;
  std::string db;
  bool export_code = true;
  double timeout = 60;
  DdsArgs dds;
};

void run(const ResultsArgs& a) {
  if (a.jobs.size() == 1 && a.quorum > 0) throw UsageError("--quorum: a vote takes two or more jobs");
  if (a.jobs.size() > static_cast<std::size_t>(kMaxVoters))
    throw UsageError(std::to_string(a.jobs.size()) + " jobs: a vote takes at most " + std::to_string(kMaxVoters));
  std::vector<JobResult> results;
  if (!a.db.empty()) {
    if (!std::filesystem::exists(a.db)) throw UsageError("--db " + a.db + ": no such file");
    const JobStore store(a.db);
    for (const std::int64_t job : a.jobs) results.push_back(load_job_result(store, job));
  } else {
    DdsParticipant participant(a.dds);
    transport::DdsControlClient client(participant.get(),
                                       std::chrono::milliseconds(static_cast<long>(a.timeout * 1000)));
    for (const std::int64_t job : a.jobs) results.push_back(client.result(job));
  }
  for (const JobResult& r : results)
    if (r.record.state == JobState::running)
      std::cerr << "cgpip: job " << r.record.id << " is still running; these are the results so far\n";
  const std::filesystem::path out = a.out;
  try {
    write_report(out,
                 results.size() == 1 ? job_report(results.front(), out / "dataset")
                                     : vote_job_report(results, a.quorum, out / "dataset"),
                 {a.export_code, true});
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  std::cout << "results: " << std::filesystem::absolute(a.out).string() << "\n";
}

}  // namespace

void add_results_command(CLI::App& app) {
  auto args = std::make_shared<ResultsArgs>();
  auto* cmd =
      app.add_subcommand("results", "Write a job's results as `cgpip train` does: best.json, masks, overlays, export");
  cmd->add_option("JOB", args->jobs,
                  "Job id; several (those `cgpip submit --vote` printed): the vote of their bests, on the first's "
                  "images")
      ->required()
      ->expected(-1);
  cmd->add_option("--quorum", args->quorum, "With several jobs: how many must mark a pixel (0: at least half)")
      ->capture_default_str()
      ->check(CLI::Range(0, kMaxVoters));
  cmd->add_option("--out", args->out, "Folder to write into")->required();
  cmd->add_option("--db", args->db, "Read the server's database file directly instead of asking the server");
  add_off_flag(*cmd, "--no-export", args->export_code, "Do not prune and export the detector as C++ into OUT/export");
  cmd->add_option("--timeout", args->timeout, "Seconds to wait for the server's answer")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  add_dds_options(*cmd, args->dds);
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
