#pragma once
// Conversions between the DDS message types (generated from idl/cgpip_messages.idl) and the island's
// SyncRequest/SyncReply. A received message is never trusted: the version, every size and every gene are
// checked, and a bad message is refused with a MessageError that names what is wrong.

#include <compare>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "cgpip/island/coordinator.hpp"
#include "cgpip_messages.h"

namespace cgpip::transport {

// 2: messages that name a job carry the epoch of the server's database; 3: a shard carries the planes that are
// not its frame's own; 4: a heartbeat carries the island's speed.
inline constexpr std::uint32_t kProtocolVersion = 4;
inline constexpr std::size_t kMaxGenomeBytes = std::size_t{256} << 10;
inline constexpr std::size_t kMaxIdBytes = 64;

class MessageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The text a DDS message points into; it must outlive the message that is written from it.
struct MessageText {
  std::string island, genome;
};

// Fills `out` for writing; its strings point into `text`.
// `epoch`: of the server's database that the job belongs to (JobStore::epoch).
void to_message(const SyncRequest& request, std::int64_t job, std::uint64_t seq, MessageText& text,
                cgpip_msg_SyncRequest& out, std::uint64_t epoch = 0);
void to_message(const SyncReply& reply, std::int64_t job, const std::string& island, std::uint64_t seq,
                MessageText& text, cgpip_msg_SyncReply& out, std::uint64_t epoch = 0);

// Validated contents of a received message.
struct ReceivedRequest {
  std::uint64_t epoch = 0;
  std::int64_t job = 0;
  std::uint64_t seq = 0;
  SyncRequest request;
};
struct ReceivedReply {
  std::uint64_t epoch = 0;
  std::int64_t job = 0;
  std::string island;
  std::uint64_t seq = 0;
  SyncReply reply;
};
ReceivedRequest from_message(const cgpip_msg_SyncRequest& message);
ReceivedReply from_message(const cgpip_msg_SyncReply& message);
// To whom a reply goes, read from its plain fields without parsing its genome: a process reads every island's
// replies, so those for other processes must cost no more than this. `island` is empty when the message's is
// missing or longer than any valid id, so it matches no island.
struct ReplyAddress {
  std::uint64_t epoch = 0;
  std::int64_t job = 0;
  std::string island;
  std::uint64_t seq = 0;
  auto operator<=>(const ReplyAddress&) const = default;
};
ReplyAddress reply_address(const cgpip_msg_SyncReply& message);

}  // namespace cgpip::transport
