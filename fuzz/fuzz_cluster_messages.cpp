// One sample from the network, as each reader of the cluster gets it: Cyclone's CDR checks, then cgpip's
// message checks, then what the server (or an island process) does with a valid one. A fresh cluster on an
// in-memory store for every input, with one running job, so that a sync or cancel has something to act on
// and every input replays alone. Exceptions of the std::exception family are what the server's threads
// catch, count and log; anything else, or a sanitizer report, is a finding.

#include <cstddef>
#include <cstdint>

#include "cdr_sample.hpp"
#include "cgpip/server/cluster.hpp"
#include "cgpip/transport/cluster_messages.hpp"
#include "cgpip/transport/control_service.hpp"
#include "cgpip/transport/messages.hpp"
#include "cluster_topics.hpp"
#include "fuzz_images.hpp"

using namespace cgpip;
using namespace cgpip::transport;
using cgpip::fuzz::Topic;

namespace {

void quiet(const std::string&) {}

// What the server's request thread does with a control request, reply included.
void serve(Cluster& cluster, const cgpip_msg_ControlRequest& m) {
  ControlReply reply;
  try {
    const ControlRequest request = from_message(m);
    reply.client = request.client;
    serve_control(cluster, request, reply, quiet);
  } catch (const std::exception& e) {
    reply.ok = false;
    reply.error = e.what();
  }
  WireText text;
  cgpip_msg_ControlReply out;
  to_message(reply, text, out);
}

// What the sync thread does, reply included.
void sync(Cluster& cluster, const cgpip_msg_SyncRequest& m) {
  const ReceivedRequest r = from_message(m);
  Coordinator* job = cluster.find_coordinator(r.job);
  if (!job) return;
  const SyncReply reply = job->sync(r.request);
  MessageText text;
  cgpip_msg_SyncReply out;
  to_message(reply, r.job, r.request.island, r.seq, text, out);
}

void handle(Topic topic, const fuzz::CdrSample& sample, Cluster& cluster) {
  switch (topic) {
    case Topic::control_request:
      return serve(cluster, *sample.get<cgpip_msg_ControlRequest>());
    case Topic::control_reply:
      from_message(*sample.get<cgpip_msg_ControlReply>(), kMaxResultBodyBytes);
      return;
    case Topic::sync_request:
      return sync(cluster, *sample.get<cgpip_msg_SyncRequest>());
    case Topic::sync_reply:
      from_message(*sample.get<cgpip_msg_SyncReply>());
      return;
    case Topic::job:
      from_message(*sample.get<cgpip_msg_JobInfo>());
      return;
    case Topic::shard: {
      const ShardNotice s = from_message(*sample.get<cgpip_msg_Shard>());
      decode_shard(s.shard, TargetKind::mask, "shard");
      return;
    }
    case Topic::assignment:
      from_message(*sample.get<cgpip_msg_Assignment>());
      return;
    case Topic::island:
      cluster.report(from_message(*sample.get<cgpip_msg_IslandStatus>()));
      cluster.tick();
      return;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || data[0] >= fuzz::kTopics.size()) return -1;  // not a topic: not kept in the corpus
  const auto topic = static_cast<Topic>(data[0]);
  const fuzz::CdrSample sample(*fuzz::kTopics[data[0]], data + 1, size - 1);
  if (!sample.get<void>()) return 0;  // Cyclone's reader would have dropped it
  static const Dataset dataset = fuzz::random_dataset({16, 12}, 7);
  JobStore store(":memory:");
  Cluster cluster(store);
  JobSettings settings;
  settings.graph_length = 10;
  settings.stop.max_evaluations = 1'000'000;
  cluster.submit("running", settings, dataset);
  try {
    handle(topic, sample, cluster);
  } catch (const std::exception&) {
    // Counted and logged by the thread that took the message; nothing else happens.
  }
  return 0;
}
