#include <iostream>

#include "cgpip/training/training_report.hpp"
#include "cgpip/training/write_report.hpp"
#include "cgpip/transport/dds_control_client.hpp"
#include "commands.hpp"
#include "dds_options.hpp"

namespace cgpip {

namespace {

struct ResultsArgs {
  std::int64_t job = 0;
  std::string out;
  std::string db;
  bool export_code = true;
  double timeout = 60;
  DdsArgs dds;
};

void run(const ResultsArgs& a) {
  JobResult result;
  if (!a.db.empty()) {
    if (!std::filesystem::exists(a.db)) throw UsageError("--db " + a.db + ": no such file");
    const JobStore store(a.db);
    result = load_job_result(store, a.job);
  } else {
    DdsParticipant participant(a.dds);
    transport::DdsControlClient client(participant.get(),
                                       std::chrono::milliseconds(static_cast<long>(a.timeout * 1000)));
    result = client.result(a.job);
  }
  if (result.record.state == JobState::running)
    std::cerr << "cgpip: job " << a.job << " is still running; these are the results so far\n";
  const std::filesystem::path out = a.out;
  write_report(out, job_report(result, out / "dataset"), {a.export_code, true});
  std::cout << "results: " << std::filesystem::absolute(a.out).string() << "\n";
}

}  // namespace

void add_results_command(CLI::App& app) {
  auto args = std::make_shared<ResultsArgs>();
  auto* cmd =
      app.add_subcommand("results", "Write a job's results as `cgpip train` does: best.json, masks, overlays, export");
  cmd->add_option("JOB", args->job, "Job id")->required();
  cmd->add_option("--out", args->out, "Folder to write into")->required();
  cmd->add_option("--db", args->db, "Read the server's database file directly instead of asking the server");
  cmd->add_flag("!--no-export", args->export_code, "Do not prune and export the detector as C++ into OUT/export");
  cmd->add_option("--timeout", args->timeout, "Seconds to wait for the server's answer")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  add_dds_options(*cmd, args->dds);
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
