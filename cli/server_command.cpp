#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <thread>

#include "cgpip/dashboard/dashboard.hpp"
#include "cgpip/server/cluster.hpp"
#include "cgpip/transport/dds_cluster_server.hpp"
#include "commands.hpp"
#include "dds_options.hpp"
#include "event_log.hpp"
#include "http_options.hpp"
#include "stop_signal.hpp"

namespace cgpip {

namespace {

struct ServerArgs {
  std::string db = "cgpip.db";
  double island_timeout = 5.0;
  HttpArgs http;
  DdsArgs dds;
};

std::unique_ptr<dashboard::Dashboard> start_dashboard(const ServerArgs& args, Cluster& cluster,
                                                      const transport::DdsClusterServer& server,
                                                      const std::function<void(const std::string&)>& log) {
  auto options = dashboard_options(args.http, args.db + ".dashboard", log);
  if (!options) return nullptr;
  dashboard::DashboardOptions& o = *options;
  o.more_metrics = [&server] {
    const transport::ServerCounters c = server.counters();
    return std::vector<dashboard::Metric>{
        {"cgpip_syncs_total", "Island syncs served", "counter", static_cast<double>(c.syncs_served)},
        {"cgpip_syncs_rejected_total", "Malformed syncs and syncs for jobs not running", "counter",
         static_cast<double>(c.syncs_rejected)},
        {"cgpip_control_requests_total", "Client requests served (submit, status, cancel, results)", "counter",
         static_cast<double>(c.controls_served)},
        {"cgpip_messages_rejected_total", "Malformed control requests and heartbeats", "counter",
         static_cast<double>(c.controls_rejected + c.heartbeats_rejected)},
        {"cgpip_islands_lost_total", "Islands taken for dead (liveliness or silence)", "counter",
         static_cast<double>(c.islands_lost)}};
  };
  auto d = std::make_unique<dashboard::Dashboard>(cluster, o);
  log("dashboard on " + d->address() + (o.token.empty() ? " (read-only: no --http-token-file)" : ""));
  return d;
}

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
  const auto web = start_dashboard(args, cluster, server, log);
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
  add_http_options(*cmd, args->http);
  add_dds_options(*cmd, args->dds);
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
