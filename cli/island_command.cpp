#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

#include <unistd.h>

#include "cgpip/island/island_pool.hpp"
#include "cgpip/transport/dds_job_source.hpp"
#include "commands.hpp"
#include "dds_options.hpp"
#include "event_log.hpp"
#include "stop_signal.hpp"

namespace cgpip {

namespace {

struct IslandArgs {
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::size_t cache_mb = 1024;
  std::string name;
  double exit_without_server = 0;
  DdsArgs dds;
};

// The process's stop flag: a signal, or (with --exit-without-server) a server out of reach for that long.
// Cyclone resolves peer names once, at start, so where a server comes back at a new address (a rescheduled
// pod) only a new island process finds it; exiting lets the orchestrator start one.
class StopFlag {
 public:
  StopFlag(const transport::DdsJobSource& source, double limit_seconds, std::function<void(const std::string&)> log)
      : thread_([this, &source, limit_seconds, log] {
          using Clock = std::chrono::steady_clock;
          auto last_seen = Clock::now();
          while (!done_) {
            if (stop_requested()) break;
            if (source.server_matched()) last_seen = Clock::now();
            const double away = std::chrono::duration<double>(Clock::now() - last_seen).count();
            if (limit_seconds > 0 && away >= limit_seconds) {
              log("no server for " + std::to_string(static_cast<int>(away)) +
                  " s (--exit-without-server): exiting, so that a new process looks the peers up again");
              no_server_ = true;
              break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
          }
          stop_ = true;
        }) {}
  ~StopFlag() {
    done_ = true;
    thread_.join();
  }
  StopFlag(const StopFlag&) = delete;
  StopFlag& operator=(const StopFlag&) = delete;
  const std::atomic<bool>& flag() const { return stop_; }
  bool no_server() const { return no_server_; }

 private:
  std::atomic<bool> stop_{false}, done_{false}, no_server_{false};
  std::thread thread_;
};

std::string default_prefix() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) std::snprintf(host, sizeof host, "host");
  return std::string(host) + "-" + std::to_string(getpid()) + "-";
}

void run(const IslandArgs& args) {
  auto log = [](const std::string& line) { log_event("cgpip island", line); };
  DdsParticipant participant(args.dds);
  transport::DdsJobSource source(participant.get(), std::chrono::seconds(2), log);
  IslandPoolSettings pool;
  pool.islands = args.threads;
  pool.id_prefix = args.name.empty() ? default_prefix() : args.name;
  // Islands of other processes draw other numbers for the same job.
  pool.first_stream = std::hash<std::string>{}(pool.id_prefix);
  pool.evaluator.cache = args.cache_mb > 0;
  pool.evaluator.cache_bytes = cache_bytes_per_island(args.cache_mb, args.threads);
  pool.log = log;
  log(std::to_string(args.threads) + " islands " + pool.id_prefix + "0.." + std::to_string(args.threads - 1) +
      " waiting for jobs on DDS domain " + std::to_string(args.dds.domain) + (args.dds.loopback ? " (loopback)" : ""));
  const StopFlag stop(source, args.exit_without_server, log);
  const IslandPoolReport report = run_island_pool(source, pool, stop.flag());
  log("stopping after " + std::to_string(report.evaluations()) + " evaluations");
  if (stop.no_server()) throw ExitStatus{3};
}

}  // namespace

void add_island_command(CLI::App& app) {
  auto args = std::make_shared<IslandArgs>();
  auto* cmd = app.add_subcommand("island", "Run islands (1+4 evolution strategies) for any server on the DDS domain");
  // --islands as in `cgpip train`, where the same number has that name.
  cmd->add_option("--threads,--islands", args->threads, "Islands, one thread each")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd->add_option("--cache-mb", args->cache_mb,
                  "Memory for cached node results, all islands together, at most 128 per island (0: no cache)")
      ->capture_default_str();
  cmd->add_option("--name", args->name, "Prefix of the island ids (default: HOST-PID-)");
  cmd->add_option("--exit-without-server", args->exit_without_server,
                  "Exit with status 3 after this many seconds without a server, for an orchestrator to restart "
                  "(0: wait forever)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  add_dds_options(*cmd, args->dds);
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
