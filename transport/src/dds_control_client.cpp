#include "cgpip/transport/dds_control_client.hpp"

#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "cgpip/transport/cluster_messages.hpp"
#include "cgpip/transport/detail/take_each.hpp"
#include "dds_entities.hpp"
#include "qos.hpp"

namespace cgpip::transport {

namespace {

using Clock = std::chrono::steady_clock;

// Unique among the clients of the domain, so a reply is never taken for another client's.
std::string new_client_id() {
  std::random_device device;
  std::ostringstream id;
  id << "ctl-" << ::getpid() << "-" << std::hex << device() << device();
  return id.str();
}

}  // namespace

struct DdsControlClient::Impl {
  Impl(dds_entity_t participant, std::chrono::milliseconds timeout);
  ~Impl();
  ControlReply request(ControlRequest request, std::size_t body_limit = kMaxJsonBytes);
  [[noreturn]] void no_server() const;
  // The writer of the command's topic. Control requests get theirs on first use: a read-only user's
  // permissions let it publish queries only, and it must still be able to ask for status.
  dds_entity_t writer_for(ControlCommand command);
  dds_entity_t create_writer(const char* topic, const char* may) const;

  dds_entity_t participant;
  std::chrono::milliseconds timeout;
  dds_domainid_t domain = 0;
  std::string client = new_client_id();
  std::uint64_t seq = 0;
  dds_entity_t control_writer = 0, query_writer = 0, reader = 0, waitset = 0;
};

DdsControlClient::Impl::Impl(dds_entity_t p, std::chrono::milliseconds t) : participant(p), timeout(t) {
  dds_get_domainid(participant, &domain);
  const detail::Qos replies = detail::request_reply_qos(4);
  query_writer = create_writer(kQueryRequestTopic, "ask for status or results");
  reader = detail::reader(participant, &cgpip_msg_ControlReply_desc, kControlReplyTopic, replies.get());
  waitset = detail::data_waitset(participant, {reader});
}

DdsControlClient::Impl::~Impl() {
  for (const dds_entity_t e : {waitset, reader, query_writer, control_writer})
    if (e > 0) dds_delete(e);
}

dds_entity_t DdsControlClient::Impl::create_writer(const char* topic, const char* may) const {
  const detail::Qos requests = detail::request_reply_qos(4, DDS_SECS(10));
  const dds_entity_t t = dds_create_topic(participant, &cgpip_msg_ControlRequest_desc, topic, nullptr, nullptr);
  const dds_entity_t w = t < 0 ? t : dds_create_writer(participant, t, requests.get(), nullptr);
  if (w == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY)
    throw ControlError(std::string("this identity may not ") + may +
                       ": its DDS Security permissions do not let it publish " + topic);
  return detail::checked(w, topic);
}

dds_entity_t DdsControlClient::Impl::writer_for(ControlCommand command) {
  if (is_query(command)) return query_writer;
  if (control_writer <= 0) control_writer = create_writer(kControlRequestTopic, "submit or cancel jobs");
  return control_writer;
}

void DdsControlClient::Impl::no_server() const {
  std::ostringstream m;
  m << "no cgpip server answered on DDS domain " << domain << " within " << timeout.count() / 1000.0 << " s ("
    << kNoServerHint << ")";
  throw ControlError(m.str());
}

ControlReply DdsControlClient::Impl::request(ControlRequest request, std::size_t body_limit) {
  const dds_entity_t writer = writer_for(request.command);
  const auto end = Clock::now() + timeout;
  while (!detail::matched_both_ways(writer, reader)) {
    if (Clock::now() >= end) no_server();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  request.client = client;
  request.seq = ++seq;
  {
    WireText text;
    cgpip_msg_ControlRequest out;
    to_message(request, text, out);
    const dds_return_t rc = dds_write(writer, &out);
    if (rc != DDS_RETCODE_OK) throw ControlError(std::string("cannot send the request: ") + dds_strretcode(rc));
  }
  while (Clock::now() < end) {
    std::optional<ControlReply> reply;
    detail::take_each<cgpip_msg_ControlReply, 1>(
        reader, [&](const cgpip_msg_ControlReply& m, const dds_sample_info_t& info) {
          // Replies to other clients, and stale ones, pass by; only this request's reply is read in full.
          const bool ours = info.valid_data && m.client && client == m.client && m.seq == request.seq;
          if (!ours) return true;
          try {
            reply = from_message(m, body_limit);
          } catch (const MessageError& e) {
            throw ControlError(std::string("the server's reply is malformed: ") + e.what());
          }
          return false;
        });
    if (reply) {
      if (!reply->ok) throw ControlError("the server refused: " + reply->error);
      return std::move(*reply);
    }
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(end - Clock::now());
    if (left.count() > 0) dds_waitset_wait(waitset, nullptr, 0, left.count());
  }
  no_server();
}

DdsControlClient::DdsControlClient(dds_entity_t participant, std::chrono::milliseconds timeout)
    : impl_(std::make_unique<Impl>(participant, timeout)) {}

DdsControlClient::~DdsControlClient() = default;

bool DdsControlClient::wait_for_server(std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (!detail::matched_both_ways(impl_->query_writer, impl_->reader)) {
    if (Clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

std::int64_t DdsControlClient::submit(const std::string& name, const JobSettings& settings, const Dataset& dataset,
                                      std::optional<std::int64_t> seed_from) {
  const ControlReply reply = impl_->request(submit_request(name, settings, dataset, seed_from));
  const auto job = reply.body.is_object() ? reply.body.find("job") : reply.body.end();
  if (job == reply.body.end() || !job->is_number_integer() || job->get<std::int64_t>() <= 0)
    throw ControlError("the server's reply is malformed: body.job: not a job id");
  return job->get<std::int64_t>();
}

std::vector<JobStatus> DdsControlClient::status(std::optional<std::int64_t> job) {
  ControlRequest r;
  r.command = ControlCommand::status;
  r.job = job.value_or(0);
  const ControlReply reply = impl_->request(std::move(r));
  std::vector<JobStatus> jobs;
  try {
    jobs = status_of(reply.body);
  } catch (const MessageError& e) {
    throw ControlError(std::string("the server's reply is malformed: ") + e.what());
  }
  if (job && (jobs.size() != 1 || jobs[0].id != *job))
    throw ControlError("the server's reply is malformed: body: not the status of job " + std::to_string(*job) +
                       " alone");
  return jobs;
}

void DdsControlClient::cancel(std::int64_t job) {
  ControlRequest r;
  r.command = ControlCommand::cancel;
  r.job = job;
  impl_->request(std::move(r));
}

JobResult DdsControlClient::result(std::int64_t job) {
  ControlRequest r;
  r.command = ControlCommand::result;
  r.job = job;
  const ControlReply reply = impl_->request(std::move(r), kMaxResultBodyBytes);
  try {
    return result_of(reply);
  } catch (const MessageError& e) {
    throw ControlError(std::string("the server's reply is malformed: ") + e.what());
  }
}

}  // namespace cgpip::transport
