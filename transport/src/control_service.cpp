#include "cgpip/transport/control_service.hpp"

namespace cgpip::transport {

void serve_control(Cluster& cluster, const ControlRequest& request, ControlReply& reply,
                   const std::function<void(const std::string&)>& say) {
  switch (request.command) {
    case ControlCommand::submit: {
      const SubmitRequest s = submit_of(request);
      const std::int64_t job = cluster.submit(s.name, s.settings, s.dataset, s.seed_from);
      reply.body = {{"job", job}};
      say("job " + std::to_string(job) + " submitted by '" + request.client + "'");
      break;
    }
    case ControlCommand::status:
      reply.body = status_body(cluster.status(request.job ? std::optional<std::int64_t>(request.job) : std::nullopt));
      break;
    case ControlCommand::cancel:
      cluster.cancel(request.job);
      say("job " + std::to_string(request.job) + " cancelled by '" + request.client + "'");
      break;
    case ControlCommand::result: {
      // The stored PNGs go out as they are: no decoding and encoding again on the server.
      const JobResult result = cluster.result(request.job, false);
      reply.body = result_body(result);
      reply.shards = cluster.shards(request.job);
      break;
    }
  }
}

}  // namespace cgpip::transport
