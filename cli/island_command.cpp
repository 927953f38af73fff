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
  DdsArgs dds;
};

std::string default_prefix() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) std::snprintf(host, sizeof host, "host");
  return std::string(host) + "-" + std::to_string(getpid()) + "-";
}

void run(const IslandArgs& args) {
  const auto& stop = stop_requested();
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
  const IslandPoolReport report = run_island_pool(source, pool, stop);
  log("stopping after " + std::to_string(report.evaluations()) + " evaluations");
}

}  // namespace

void add_island_command(CLI::App& app) {
  auto args = std::make_shared<IslandArgs>();
  auto* cmd = app.add_subcommand("island", "Run islands (1+4 evolution strategies) for any server on the DDS domain");
  cmd->add_option("--threads", args->threads, "Islands, one thread each")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd->add_option("--cache-mb", args->cache_mb,
                  "Memory for cached node results, all islands together, at most 128 per island (0: no cache)")
      ->capture_default_str();
  cmd->add_option("--name", args->name, "Prefix of the island ids (default: HOST-PID-)");
  add_dds_options(*cmd, args->dds);
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
