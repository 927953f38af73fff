#pragma once
// A server, an island process and a control client on one loopback DDS domain, each on its own
// participant as if in separate processes, around a Cluster on a fresh job store.

#include <dds/dds.h>

#include "cgpip/server/cluster.hpp"
#include "cgpip/transport/dds_cluster_server.hpp"
#include "cgpip/transport/loopback_domain.hpp"
#include "support/demo_samples.hpp"
#include "support/temp_dir.hpp"
#include "support/wait.hpp"

namespace cgpip::test {

struct DdsDomain {
  dds_entity_t domain;
  explicit DdsDomain(dds_domainid_t id) : domain(transport::create_loopback_domain(id)) {}
  ~DdsDomain() { dds_delete(domain); }
  dds_entity_t participant(dds_domainid_t id) const { return dds_create_participant(id, nullptr, nullptr); }
};

struct ClusterServer {
  TempDir dir{"dds_cluster"};
  JobStore store{dir.path() / "jobs.db"};
  Cluster cluster;
  transport::DdsClusterServer server;
  ClusterServer(dds_entity_t participant, double island_timeout_seconds = 30.0)
      : cluster(store, ClusterOptions{island_timeout_seconds, {}}), server(participant, cluster) {}
};

inline Dataset small_dataset() {
  Dataset d;
  d.name = "demo";
  d.kind = TargetKind::mask;
  d.train = demo_samples(0, 3, {64, 48});
  d.validation = demo_samples(7, 1, {64, 48});
  return d;
}

inline JobSettings small_job(std::uint64_t max_evaluations = 400) {
  JobSettings s;
  s.graph_length = 15;
  s.sync_interval = 5;
  s.stop.max_evaluations = max_evaluations;
  return s;
}

}  // namespace cgpip::test
