#pragma once
// The client side of `cgpip submit/status/wait/cancel/results`: one request, one reply, over Cyclone
// DDS. A reply is validated like any message from the network.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <dds/dds.h>
#include <nlohmann/json.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/server/job_result.hpp"
#include "cgpip/server/job_settings.hpp"
#include "cgpip/server/job_status.hpp"

namespace cgpip::transport {

// No server answered in time, or the server refused the request; the message says which and why.
class ControlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What to check when no server answers, for the messages that say so.
inline constexpr const char* kNoServerHint =
    "is `cgpip server` running on this domain? A server started with --security answers only peers whose "
    "certificate its authority signed";

class DdsControlClient {
 public:
  DdsControlClient(dds_entity_t participant, std::chrono::milliseconds timeout = std::chrono::seconds(10));
  ~DdsControlClient();

  // Blocks until a server is discovered or the timeout passes; returns whether one is.
  bool wait_for_server(std::chrono::milliseconds timeout);

  // Sends the dataset (one PNG-encoded image and target per shard) and returns the new job's id.
  std::int64_t submit(const std::string& name, const JobSettings& settings, const Dataset& dataset,
                      std::optional<std::int64_t> seed_from = std::nullopt);
  // Cluster::status() of the server; with `job`, exactly that job.
  std::vector<JobStatus> status(std::optional<std::int64_t> job = std::nullopt);
  void cancel(std::int64_t job);
  JobResult result(std::int64_t job);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cgpip::transport
