// `cgpip status`, `cgpip wait` and `cgpip cancel`: a job's state, as the server reports it.

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include "cgpip/transport/cluster_messages.hpp"
#include "cgpip/transport/dds_control_client.hpp"
#include "commands.hpp"
#include "dds_options.hpp"
#include "stop_signal.hpp"

namespace cgpip {

namespace {

struct JobStateArgs {
  std::optional<std::int64_t> job;
  std::vector<std::int64_t> jobs;  // `wait`: one or more
  bool json = false;
  double timeout = 10;
  DdsArgs dds;
};

std::chrono::milliseconds timeout_of(const JobStateArgs& a) {
  return std::chrono::milliseconds(static_cast<long>(a.timeout * 1000));
}

// "-" for what is not known: no best yet, or a score without validation images (NaN).
std::string number(std::optional<double> v, int precision) {
  if (!v || !std::isfinite(*v)) return "-";
  std::ostringstream o;
  o << std::fixed << std::setprecision(precision) << *v;
  return o.str();
}

// A vote's member jobs differ only at the end of their names ("scenes (vote member 2 of 4)"), so the column is as
// wide as the longest name, up to kNameColumn; a longer name keeps its start and its end.
constexpr std::size_t kNameColumn = 40;

std::string shown_name(const std::string& name) {
  if (name.size() <= kNameColumn) return name;
  const std::size_t tail = kNameColumn / 2 - 2;
  return name.substr(0, kNameColumn - tail - 3) + "..." + name.substr(name.size() - tail);
}

void print_table(const std::vector<JobStatus>& jobs) {
  std::size_t width = 4;
  for (const JobStatus& j : jobs) width = std::max(width, shown_name(j.name).size());
  const int name_width = static_cast<int>(width) + 2;
  std::cout << std::left << std::setw(5) << "ID" << std::setw(name_width) << "NAME" << std::setw(11) << "STATE"
            << std::right << std::setw(11) << "EVALS" << std::setw(9) << "BEST" << std::setw(8) << "TRAIN"
            << std::setw(8) << "VAL" << std::setw(9) << "ISLANDS" << std::setw(9) << "SECONDS"
            << "  REASON\n";
  for (const JobStatus& j : jobs) {
    std::cout << std::left << std::setw(5) << j.id << std::setw(name_width) << shown_name(j.name) << std::setw(11)
              << to_string(j.state) << std::right << std::setw(11) << j.evaluations << std::setw(9)
              << number(j.best_fitness, 4) << std::setw(8) << number(j.training_score, 3) << std::setw(8)
              << number(j.validation_score, 3) << std::setw(9) << j.islands.size() << std::setw(9)
              << number(j.seconds, 0) << "  " << j.stop_reason << "\n";
  }
}

void status(const JobStateArgs& a) {
  DdsParticipant participant(a.dds);
  transport::DdsControlClient client(participant.get(), timeout_of(a));
  const std::vector<JobStatus> jobs = client.status(a.job);
  if (a.json)
    std::cout << transport::status_body(jobs).dump(2) << "\n";
  else
    print_table(jobs);
}

// Polls until every job ends, in turn; a server that is away (restarting) is waited for. With one job it prints its
// final state, with several "ID STATE" for each, as each ends.
void wait(const JobStateArgs& a) {
  const auto& stop = stop_requested();
  DdsParticipant participant(a.dds);
  transport::DdsControlClient client(participant.get(), timeout_of(a));
  std::string last;
  bool away = false, all_done = true;
  std::size_t next = 0;
  while (!stop) {
    try {
      const std::int64_t id = a.jobs[next];
      const JobStatus job = client.status(id).at(0);
      away = false;
      std::ostringstream line;
      line << "job " << id << " " << to_string(job.state) << ": " << job.evaluations << " evaluations, best "
           << number(job.best_fitness, 4) << ", validation " << number(job.validation_score, 3) << ", "
           << job.islands.size() << " islands";
      if (line.str() != last) std::cerr << "cgpip: " << line.str() << "\n";
      last = line.str();
      if (has_ended(job.state)) {
        std::cout << (a.jobs.size() > 1 ? std::to_string(id) + " " : std::string()) << to_string(job.state) << "\n";
        all_done = all_done && job.state == JobState::done;
        if (++next == a.jobs.size()) {
          if (!all_done) throw ExitStatus{3};
          return;
        }
        continue;  // the next job may have ended already
      }
    } catch (const transport::ControlError& e) {
      if (!away) std::cerr << "cgpip: " << e.what() << "; still waiting\n";
      away = true;
    }
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  throw ExitStatus{130};
}

void cancel(const JobStateArgs& a) {
  DdsParticipant participant(a.dds);
  transport::DdsControlClient client(participant.get(), timeout_of(a));
  client.cancel(*a.job);
  std::cout << "job " << *a.job << " cancelled\n";
}

enum class JobArg { optional, one, several };

CLI::App* add(CLI::App& app, const char* name, const char* help, const std::shared_ptr<JobStateArgs>& args,
              JobArg job_arg) {
  auto* cmd = app.add_subcommand(name, help);
  if (job_arg == JobArg::several) {
    cmd->add_option("JOB", args->jobs, "Job id; several (a vote's members): each in turn")->required()->expected(-1);
  } else {
    auto* job = cmd->add_option("JOB", args->job, "Job id");
    if (job_arg == JobArg::one) job->required();
  }
  cmd->add_option("--timeout", args->timeout, "Seconds to wait for the server's answer")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  add_dds_options(*cmd, args->dds);
  return cmd;
}

}  // namespace

void add_job_state_commands(CLI::App& app) {
  auto status_args = std::make_shared<JobStateArgs>();
  auto* s =
      add(app, "status", "Show every job, or one: state, evaluations, best, islands", status_args, JobArg::optional);
  s->add_flag("--json", status_args->json, "Print JSON instead of a table");
  s->callback([status_args] { status(*status_args); });

  auto wait_args = std::make_shared<JobStateArgs>();
  add(app, "wait",
      "Wait until a job ends, or several; prints the final state, \"ID STATE\" each with several (exit 0: all done, "
      "3: one cancelled or failed)",
      wait_args, JobArg::several)
      ->callback([wait_args] { wait(*wait_args); });

  auto cancel_args = std::make_shared<JobStateArgs>();
  add(app, "cancel", "Stop a job now; its islands move to other jobs", cancel_args, JobArg::one)
      ->callback([cancel_args] { cancel(*cancel_args); });
}

}  // namespace cgpip
