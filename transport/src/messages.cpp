#include "cgpip/transport/messages.hpp"

#include <cstring>

#include "cgpip/genome/genome_json.hpp"
#include "message_checks.hpp"

namespace cgpip::transport {

using detail::bounded;
using detail::c_text;
using detail::check_version;
using detail::fitness_of;
using detail::genome_of;

void to_message(const SyncRequest& request, std::int64_t job, std::uint64_t seq, MessageText& text,
                cgpip_msg_SyncRequest& out, std::uint64_t epoch) {
  text.island = request.island;
  text.genome = genome_to_json(request.best).dump();
  out = {};
  out.version = kProtocolVersion;
  out.epoch = epoch;
  out.job = job;
  out.island = c_text(text.island);
  out.seq = seq;
  out.genome = c_text(text.genome);
  out.fitness = request.fitness;
  out.new_evaluations = request.new_evaluations;
}

void to_message(const SyncReply& reply, std::int64_t job, const std::string& island, std::uint64_t seq,
                MessageText& text, cgpip_msg_SyncReply& out, std::uint64_t epoch) {
  text.island = island;
  text.genome = reply.better ? genome_to_json(*reply.better).dump() : std::string();
  out = {};
  out.version = kProtocolVersion;
  out.epoch = epoch;
  out.job = job;
  out.island = c_text(text.island);
  out.seq = seq;
  out.has_better = reply.better.has_value();
  out.genome = c_text(text.genome);
  out.fitness = reply.better_fitness;
  out.stop = reply.stop;
}

ReceivedRequest from_message(const cgpip_msg_SyncRequest& m) {
  check_version(m.version);
  ReceivedRequest r;
  r.epoch = m.epoch;
  r.job = m.job;
  r.seq = m.seq;
  r.request.island = bounded(m.island, kMaxIdBytes, "island");
  r.request.best = genome_of(m.genome);
  r.request.fitness = fitness_of(m.fitness);
  r.request.new_evaluations = m.new_evaluations;
  return r;
}

ReplyAddress reply_address(const cgpip_msg_SyncReply& m) {
  ReplyAddress a{m.epoch, m.job, {}, m.seq};
  if (m.island) {
    const std::size_t n = strnlen(m.island, kMaxIdBytes + 1);
    if (n <= kMaxIdBytes) a.island.assign(m.island, n);
  }
  return a;
}

ReceivedReply from_message(const cgpip_msg_SyncReply& m) {
  check_version(m.version);
  ReceivedReply r;
  r.epoch = m.epoch;
  r.job = m.job;
  r.island = bounded(m.island, kMaxIdBytes, "island");
  r.seq = m.seq;
  r.reply.stop = m.stop;
  if (m.has_better) {
    r.reply.better = genome_of(m.genome);
    r.reply.better_fitness = fitness_of(m.fitness);
  }
  return r;
}

}  // namespace cgpip::transport
