#pragma once
// The cluster's message types in the order the first byte of a fuzz input picks them.

#include <array>

#include "cgpip_messages.h"

namespace cgpip::fuzz {

enum class Topic : unsigned char {
  control_request,
  control_reply,
  sync_request,
  sync_reply,
  job,
  shard,
  assignment,
  island
};

inline const std::array<const dds_topic_descriptor_t*, 8> kTopics = {
    &cgpip_msg_ControlRequest_desc, &cgpip_msg_ControlReply_desc, &cgpip_msg_SyncRequest_desc,
    &cgpip_msg_SyncReply_desc,      &cgpip_msg_JobInfo_desc,      &cgpip_msg_Shard_desc,
    &cgpip_msg_Assignment_desc,     &cgpip_msg_IslandStatus_desc};

}  // namespace cgpip::fuzz
