#pragma once
// A live view of a server's cluster in a browser, and its metrics for monitoring:
//   /                the jobs: state, evaluations and their rate, best fitness, training and validation scores
//   /job/N           one job: fitness and validation curves, its best detector's overlays on the validation
//                    images (found, false alarm, missed), the graph, the C++ listing, downloads, cancel
//   /islands         every live island: job, evaluations per second, last report
//   /api/...         JSON; /api/status mirrors `cgpip status --json`, with a version field
//   /metrics         the Prometheus text format
// It listens on 127.0.0.1 unless told otherwise. Cancelling needs the token given at start (an
// "Authorization: Bearer TOKEN" header); without a token, nothing that changes state is served. Pages put
// every name they show into the DOM as text, never as HTML.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cgpip/server/cluster.hpp"

namespace cgpip::dashboard {

// A counter or gauge of the server beyond the cluster's own, e.g. the transport's syncs.
struct Metric {
  std::string name;  // e.g. cgpip_syncs_total
  std::string help;
  std::string type;  // counter or gauge
  double value = 0;
};

struct DashboardOptions {
  std::string host = "127.0.0.1";
  int port = 8080;    // 0: any free port (see Dashboard::port)
  std::string token;  // empty: cancel is refused
  // Where each job's results (best.json, overlays, export) are written for the pages, as `cgpip results`
  // writes them; made fresh when the job's best changes.
  std::filesystem::path cache_dir;
  std::function<std::vector<Metric>()> more_metrics;
  std::function<void(const std::string&)> log;
};

class Dashboard {
 public:
  // Serves at once, on threads of its own; `cluster` must outlive this object. Throws std::runtime_error
  // naming the address when it cannot listen.
  Dashboard(Cluster& cluster, DashboardOptions options);
  ~Dashboard();
  Dashboard(const Dashboard&) = delete;
  Dashboard& operator=(const Dashboard&) = delete;
  int port() const;
  // http://HOST:PORT
  std::string address() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// "HOST:PORT" or ":PORT" or "PORT" into its parts; throws std::invalid_argument naming what is wrong.
void parse_listen_address(const std::string& text, std::string& host, int& port);

}  // namespace cgpip::dashboard
