#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "cgpip/server/cluster.hpp"
#include "cgpip/transport/dds_cluster_server.hpp"
#include "commands.hpp"
#include "dds_options.hpp"
#include "event_log.hpp"
#include "stop_signal.hpp"

namespace cgpip {

namespace {

struct ServerArgs {
  std::string db = "cgpip.db";
  double island_timeout = 5.0;
  DdsArgs dds;
};

void run(const ServerArgs& args) {
  const auto& stop = stop_requested();
  auto log = [](const std::string& line) { log_event("cgpip server", line); };
  JobStore store(args.db);
  ClusterOptions options;
  options.island_timeout_seconds = args.island_timeout;
  options.log = log;
  Cluster cluster(store, options);
  DdsParticipant participant(args.dds);
  transport::DdsClusterServer server(participant.get(), cluster, log);
  log("serving " + std::to_string(cluster.running_jobs().size()) + " running jobs from " +
      std::filesystem::absolute(args.db).string() + " on DDS domain " + std::to_string(args.dds.domain) +
      (args.dds.loopback ? " (loopback)" : ""));
  while (!stop && !server.stepped_down()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  // Stepped down: the older server keeps the domain; this one ends with an error that says which it is.
  if (const auto why = server.stepped_down()) throw std::runtime_error(*why);
  const transport::ServerCounters c = server.counters();
  log("stopping; served " + std::to_string(c.syncs_served) + " syncs and " + std::to_string(c.controls_served) +
      " requests, rejected " + std::to_string(c.syncs_rejected + c.controls_rejected + c.heartbeats_rejected) +
      " messages");
}

}  // namespace

void add_server_command(CLI::App& app) {
  auto args = std::make_shared<ServerArgs>();
  auto* cmd =
      app.add_subcommand("server", "Run the coordinating server: jobs, shards and bests in SQLite, islands over DDS");
  cmd->add_option("--db", args->db, "SQLite database (created when missing; jobs resume from it)")
      ->capture_default_str();
  cmd->add_option("--island-timeout", args->island_timeout,
                  "Seconds of silence after which an island is taken for dead")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 3600.0));
  add_dds_options(*cmd, args->dds);
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
