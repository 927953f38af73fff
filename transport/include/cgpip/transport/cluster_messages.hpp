#pragma once
// Conversions between the DDS message types of the cluster (jobs, shards, assignments, heartbeats and
// the control requests of `cgpip submit/status/cancel/results`) and plain C++ values. As for the sync
// (messages.hpp), a received message is never trusted: version, sizes, ids, names, JSON, settings,
// genes and images are all checked, and a bad message is a MessageError that names the field.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/image_input/read_image.hpp"
#include "cgpip/island/job_source.hpp"
#include "cgpip/server/job_result.hpp"
#include "cgpip/server/job_settings.hpp"
#include "cgpip/server/job_status.hpp"
#include "cgpip/server/job_store.hpp"
#include "cgpip/transport/messages.hpp"
#include "cgpip_messages.h"

namespace cgpip::transport {

inline constexpr const char* kJobTopic = "cgpip_job";
inline constexpr const char* kShardTopic = "cgpip_shard";
inline constexpr const char* kAssignmentTopic = "cgpip_assignment";
inline constexpr const char* kIslandTopic = "cgpip_island";
// Requests that change the cluster (submit, cancel) and requests that only read it (status, result) have
// topics of their own, so that DDS Security's permissions can let a read-only user publish only queries.
inline constexpr const char* kControlRequestTopic = "cgpip_control_request";
inline constexpr const char* kQueryRequestTopic = "cgpip_query_request";
inline constexpr const char* kControlReplyTopic = "cgpip_control_reply";

inline constexpr std::size_t kMaxNameBytes = 256;
inline constexpr std::size_t kMaxJsonBytes = std::size_t{1} << 20;
inline constexpr std::size_t kMaxResultBodyBytes = std::size_t{64} << 20;  // a result carries the job's history
inline constexpr std::size_t kMaxPngBytes = std::size_t{32} << 20;         // each image and each target
inline constexpr std::size_t kMaxShards = 1000;                            // per message, and per job
inline constexpr std::size_t kMaxShardBytes = std::size_t{512} << 20;      // all images of one message
// Checked in the PNG header before decoding, so a small file cannot unpack into gigabytes.
inline constexpr std::uint64_t kMaxImagePixels = image_input::kMaxImagePixels;
// All images of one job together, also checked in the headers before decoding: each image is capped, but a
// thousand of them would still unpack into tens of GiB on the server and on every island. 2^26 pixels is
// some 200 camera frames of 640x480, about 1 GiB once decoded into planes.
inline constexpr std::uint64_t kMaxJobPixels = kMaxDatasetPixels;

// Text and sequences a message to be written points into; keep it until dds_write returns. Image bytes
// are not copied: they point into the EncodedShards given to to_message, which must live as long.
class WireText {
 public:
  char* text(std::string s);
  dds_sequence_cgpip_msg_ShardData shards(const std::vector<EncodedShard>& shards);
  void fill(const EncodedShard& shard, cgpip_msg_ShardData& out);

 private:
  std::deque<std::string> strings_;  // a deque: its elements never move, so the pointers handed out stay valid
  std::deque<std::vector<cgpip_msg_ShardData>> sequences_;
};

std::string_view to_string(TargetKind kind);

// A job as the server publishes it (topic cgpip_job).
struct JobNotice {
  std::int64_t job = 0;
  std::string name;
  bool running = true;  // false: ended, islands leave it and drop its images
  JobSettings settings;
  TargetKind kind = TargetKind::mask;
  std::uint32_t training_shards = 0;
  std::uint64_t epoch = 0;  // of the server's database (JobStore::epoch): ids are unique within one only
};

// One training image of a job (topic cgpip_shard); `shard.index` is the index among the training shards.
struct ShardNotice {
  std::int64_t job = 0;
  std::uint32_t count = 0;
  EncodedShard shard;
  std::uint64_t epoch = 0;
};

// Which job an island should work on (topic cgpip_assignment); 0: idle.
struct AssignmentNotice {
  std::string island;
  std::int64_t job = 0;
  std::uint64_t epoch = 0;
};

enum class ControlCommand { submit, status, cancel, result };
std::string_view to_string(ControlCommand command);
// Whether the command only reads the cluster, and so travels on kQueryRequestTopic.
bool is_query(ControlCommand command);

struct ControlRequest {
  std::string client;
  std::uint64_t seq = 0;
  ControlCommand command = ControlCommand::status;
  std::int64_t job = 0;  // status: 0 for every job
  nlohmann::json body = nlohmann::json::object();
  std::vector<EncodedShard> shards;
};

struct ControlReply {
  std::string client;
  std::uint64_t seq = 0;
  bool ok = true;
  std::string error;
  nlohmann::json body = nlohmann::json::object();
  std::vector<EncodedShard> shards;
};

void to_message(const JobNotice& job, WireText& text, cgpip_msg_JobInfo& out);
// The image bytes are not copied: `shard` must outlive the write.
void to_message(std::int64_t job, std::uint32_t count, const EncodedShard& shard, WireText& text, cgpip_msg_Shard& out,
                std::uint64_t epoch = 0);
void to_message(const AssignmentNotice& assignment, WireText& text, cgpip_msg_Assignment& out);
// `epoch`: of the jobs the island knows (0: none yet); the message's epoch field is read by the server as is.
void to_message(const IslandHeartbeat& heartbeat, WireText& text, cgpip_msg_IslandStatus& out, std::uint64_t epoch = 0);
void to_message(const ControlRequest& request, WireText& text, cgpip_msg_ControlRequest& out);
void to_message(const ControlReply& reply, WireText& text, cgpip_msg_ControlReply& out);

JobNotice from_message(const cgpip_msg_JobInfo& message);
ShardNotice from_message(const cgpip_msg_Shard& message);
AssignmentNotice from_message(const cgpip_msg_Assignment& message);
IslandHeartbeat from_message(const cgpip_msg_IslandStatus& message);
ControlRequest from_message(const cgpip_msg_ControlRequest& message);
// `body_limit`: kMaxResultBodyBytes for the reply to a result request, else kMaxJsonBytes.
ControlReply from_message(const cgpip_msg_ControlReply& message, std::size_t body_limit = kMaxJsonBytes);

// The sender id a received message claims, cut to the longest valid id, for logs; "?" when missing.
std::string claimed_id(const char* text);

// Images: PNG as the job store keeps them. Training samples first, then validation, numbered from 0.
// A shard carries an image's frame, from which the receiver makes the 7 planes; a sample whose planes are
// something else (the pages of a multi-page TIFF) carries them too (pack_planes), so the cluster trains on the
// inputs `cgpip train` would.
std::vector<EncodedShard> encode_dataset(const Dataset& dataset, bool with_validation = true);
// Decodes and checks one shard (8-bit 1- or 3-channel image, CV_8UC1 target of the same size) and adds
// its planes: the frame's 7, or the carried ones (whole planes of the frame's size, finite); Type A targets
// become CV_32FC1 as JobStore::load_dataset makes them. `field` names the shard in errors, e.g. "shards[3]".
Sample decode_shard(const EncodedShard& shard, TargetKind kind, const std::string& field);
// At least one training shard.
// The pixels of a shard's image, from its PNG header; a MessageError naming `field` when it is not a PNG or
// larger than kMaxImagePixels.
std::uint64_t shard_pixels(const EncodedShard& shard, const std::string& field);
// Throws when a job's images, `total` pixels from their PNG headers, are more than kMaxJobPixels.
void check_job_pixels(std::uint64_t total, const std::string& field);
Dataset decode_dataset(const std::vector<EncodedShard>& shards, TargetKind kind, const std::string& name);

// submit: the request without client and seq, and what the server reads from it.
struct SubmitRequest {
  std::string name;
  JobSettings settings;
  std::optional<std::int64_t> seed_from;
  Dataset dataset;
};
ControlRequest submit_request(const std::string& name, const JobSettings& settings, const Dataset& dataset,
                              std::optional<std::int64_t> seed_from);
SubmitRequest submit_of(const ControlRequest& request);

// status: the reply body, which is also what `cgpip status --json` prints (an array of jobs with keys
// id, name, state, settings, shards, evaluations, seconds, best_fitness, training_score,
// validation_score, rejected_claims, stop_reason and islands), and its reading: every field is checked.
nlohmann::json status_body(const std::vector<JobStatus>& jobs);
std::vector<JobStatus> status_of(const nlohmann::json& body);

// result: the reply body (a JobResult without its images, which travel as shards) and its reading.
nlohmann::json result_body(const JobResult& result);
JobResult result_of(const ControlReply& reply);

}  // namespace cgpip::transport
