#include "cgpip/transport/cluster_messages.hpp"

#include <cmath>
#include <cstring>
#include <set>

#include <opencv2/imgcodecs.hpp>

#include "cgpip/datasets/planes.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/image_input/image_header.hpp"
#include "cgpip/island/island_speed.hpp"
#include "message_checks.hpp"

namespace cgpip::transport {

using detail::bounded;
using detail::check_version;
using detail::fitness_of;
using detail::id_of;

namespace {

[[noreturn]] void fail(const std::string& field, const std::string& what) { throw MessageError(field + ": " + what); }

// Names end up in file names (`cgpip results` writes one file per image), so they must not be paths.
std::string name_of(const char* text, const std::string& field) {
  std::string name = bounded(text, kMaxNameBytes, field.c_str());
  if (name.empty()) fail(field, "empty");
  if (name == "." || name == "..") fail(field, "'" + name + "' is not a name");
  for (const char c : name)
    if (c == '/' || c == '\\' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      fail(field, "contains a path separator or a control character");
  return name;
}

nlohmann::json json_of(const char* text, std::size_t limit, const std::string& field) {
  const std::string s = bounded(text, limit, field.c_str());
  try {
    return parse_bounded_json(s);
  } catch (const JsonInputError& e) {
    fail(field, e.what());
  }
}

JobSettings settings_of(const nlohmann::json& json, const std::string& field) {
  try {
    return job_settings_from_json(json);
  } catch (const SettingsError& e) {
    const std::string_view what = e.what(), prefix = "settings: ";
    fail(field, std::string(what.starts_with(prefix) ? what.substr(prefix.size()) : what));
  } catch (const nlohmann::json::exception& e) {
    fail(field, e.what());
  }
}

TargetKind kind_of(const std::string& s, const std::string& field) {
  if (s == "mask") return TargetKind::mask;
  if (s == "image") return TargetKind::image;
  fail(field, "'" + s.substr(0, 16) + "' is neither \"mask\" nor \"image\"");
}

std::vector<unsigned char> bytes_of(const dds_sequence_octet& seq, const std::string& field) {
  if (seq._length == 0) fail(field, "empty");
  if (seq._length > kMaxPngBytes) fail(field, "larger than " + std::to_string(kMaxPngBytes) + " bytes");
  if (!seq._buffer) fail(field, "missing");
  return std::vector<unsigned char>(seq._buffer, seq._buffer + seq._length);
}

EncodedShard shard_of(const cgpip_msg_ShardData& m, std::int64_t index, const std::string& field) {
  EncodedShard s;
  s.index = index;
  s.validation = m.validation;
  s.name = name_of(m.name, field + ".name");
  s.image_png = bytes_of(m.image, field + ".image");
  s.target_png = bytes_of(m.target, field + ".target");
  if (m.planes._length > 0) {
    if (!m.planes._buffer) fail(field + ".planes", "missing");
    if (m.planes._length > kMaxShardBytes)
      fail(field + ".planes", "larger than " + std::to_string(kMaxShardBytes) + " bytes");
    // unpack_planes checks that the length is whole planes of the image's size.
    s.planes.assign(m.planes._buffer, m.planes._buffer + m.planes._length);
  }
  return s;
}

std::vector<EncodedShard> shards_of(const dds_sequence_cgpip_msg_ShardData& seq) {
  if (seq._length > kMaxShards)
    fail("shards", std::to_string(seq._length) + " is more than " + std::to_string(kMaxShards));
  if (seq._length > 0 && !seq._buffer) fail("shards", "missing");
  std::uint64_t total = 0;
  for (std::uint32_t i = 0; i < seq._length; ++i)
    total +=
        std::uint64_t{seq._buffer[i].image._length} + seq._buffer[i].target._length + seq._buffer[i].planes._length;
  if (total > kMaxShardBytes) fail("shards", "more than " + std::to_string(kMaxShardBytes) + " bytes in all");
  std::vector<EncodedShard> out;
  out.reserve(seq._length);
  for (std::uint32_t i = 0; i < seq._length; ++i)
    out.push_back(shard_of(seq._buffer[i], i, "shards[" + std::to_string(i) + "]"));
  return out;
}

// The size from the PNG header, before anything is decoded.
std::uint64_t png_header_pixels(const std::vector<unsigned char>& png, const std::string& field) {
  const std::optional<image_input::ImageHeader> h = image_input::read_image_header(png);
  if (!h || h->format != image_input::ImageFormat::png) fail(field, "not a PNG file");
  if (h->pixels > kMaxImagePixels)
    fail(field, std::to_string(h->width) + "x" + std::to_string(h->height) + " pixels is more than " +
                    std::to_string(kMaxImagePixels));
  return h->pixels;
}

cv::Mat decoded(const std::vector<unsigned char>& png, const std::string& field) {
  png_header_pixels(png, field);
  cv::Mat m = cv::imdecode(png, cv::IMREAD_UNCHANGED);
  if (m.empty()) fail(field, "not a decodable PNG image");
  return m;
}

std::vector<unsigned char> png_of(const cv::Mat& image, const std::string& what) {
  std::vector<unsigned char> bytes;
  if (image.empty() || !cv::imencode(".png", image, bytes)) throw MessageError("cannot encode " + what + " as PNG");
  return bytes;
}

// Reading JSON from the network: each accessor names the field it found missing or of the wrong type.
const nlohmann::json& member(const nlohmann::json& object, const char* key, const std::string& where) {
  if (!object.is_object()) fail(where, "not an object");
  const auto it = object.find(key);
  if (it == object.end()) fail(where + "." + key, "missing");
  return *it;
}

std::string text_at(const nlohmann::json& object, const char* key, const std::string& where, std::size_t limit) {
  const nlohmann::json& v = member(object, key, where);
  if (!v.is_string()) fail(where + "." + key, "not a string");
  const auto& s = v.get_ref<const std::string&>();
  if (s.size() > limit) fail(where + "." + key, "longer than " + std::to_string(limit) + " bytes");
  return s;
}

double number_at(const nlohmann::json& object, const char* key, const std::string& where) {
  const nlohmann::json& v = member(object, key, where);
  if (!v.is_number() || !std::isfinite(v.get<double>())) fail(where + "." + key, "not a finite number");
  return v.get<double>();
}

// A score may be undefined (no validation images); JSON writes NaN as null.
double score_at(const nlohmann::json& object, const char* key, const std::string& where) {
  if (member(object, key, where).is_null()) return std::nan("");
  return number_at(object, key, where);
}

std::uint64_t count_at(const nlohmann::json& object, const char* key, const std::string& where) {
  const nlohmann::json& v = member(object, key, where);
  if (!v.is_number_unsigned()) fail(where + "." + key, "not a count");
  return v.get<std::uint64_t>();
}

std::int64_t id_at(const nlohmann::json& object, const char* key, const std::string& where) {
  const nlohmann::json& v = member(object, key, where);
  if (!v.is_number_integer() || v.get<std::int64_t>() <= 0) fail(where + "." + key, "not a job id");
  return v.get<std::int64_t>();
}

bool flag_at(const nlohmann::json& object, const char* key, const std::string& where) {
  const nlohmann::json& v = member(object, key, where);
  if (!v.is_boolean()) fail(where + "." + key, "not true or false");
  return v.get<bool>();
}

std::string name_at(const nlohmann::json& object, const char* key, const std::string& where) {
  const std::string s = text_at(object, key, where, kMaxNameBytes);
  return name_of(s.c_str(), where + "." + key);
}

// The text is not repeated: what a forger sent has no place in a log line.
JobState state_at(const nlohmann::json& object, const char* key, const std::string& where) {
  const std::string text = text_at(object, key, where, 16);
  try {
    return job_state_from_string(text);
  } catch (const JobStateError&) {
    fail(where + "." + key, "not a job state (queued, running, done, cancelled or failed)");
  }
}

ControlCommand command_of(const std::string& s) {
  for (const ControlCommand c :
       {ControlCommand::submit, ControlCommand::status, ControlCommand::cancel, ControlCommand::result})
    if (s == to_string(c)) return c;
  fail("command", "'" + s + "' is not submit, status, cancel or result");
}

}  // namespace

char* WireText::text(std::string s) { return strings_.emplace_back(std::move(s)).data(); }

void WireText::fill(const EncodedShard& shard, cgpip_msg_ShardData& out) {
  out = {};
  out.validation = shard.validation;
  out.name = text(shard.name);
  // Written, never freed by DDS (_release false): the bytes stay the caller's.
  out.image._buffer = const_cast<std::uint8_t*>(shard.image_png.data());
  out.image._length = out.image._maximum = static_cast<std::uint32_t>(shard.image_png.size());
  out.target._buffer = const_cast<std::uint8_t*>(shard.target_png.data());
  out.target._length = out.target._maximum = static_cast<std::uint32_t>(shard.target_png.size());
  out.planes._buffer = const_cast<std::uint8_t*>(shard.planes.data());
  out.planes._length = out.planes._maximum = static_cast<std::uint32_t>(shard.planes.size());
}

dds_sequence_cgpip_msg_ShardData WireText::shards(const std::vector<EncodedShard>& shards) {
  auto& seq = sequences_.emplace_back(shards.size());
  for (std::size_t i = 0; i < shards.size(); ++i) fill(shards[i], seq[i]);
  dds_sequence_cgpip_msg_ShardData out{};
  out._buffer = seq.data();
  out._length = out._maximum = static_cast<std::uint32_t>(seq.size());
  return out;
}

std::string_view to_string(TargetKind kind) { return kind == TargetKind::mask ? "mask" : "image"; }

std::string_view to_string(ControlCommand command) {
  switch (command) {
    case ControlCommand::submit:
      return "submit";
    case ControlCommand::status:
      return "status";
    case ControlCommand::cancel:
      return "cancel";
    case ControlCommand::result:
      return "result";
  }
  return "?";
}

bool is_query(ControlCommand command) { return command == ControlCommand::status || command == ControlCommand::result; }

std::string claimed_id(const char* text) { return text ? std::string(text, strnlen(text, kMaxIdBytes)) : "?"; }

void to_message(const JobNotice& job, WireText& text, cgpip_msg_JobInfo& out) {
  out = {};
  out.version = kProtocolVersion;
  out.epoch = job.epoch;
  out.job = job.job;
  out.name = text.text(job.name);
  out.state = text.text(job.running ? "running" : "ended");
  out.settings = text.text(to_json(job.settings).dump());
  out.kind = text.text(std::string(to_string(job.kind)));
  out.training_shards = job.training_shards;
}

void to_message(std::int64_t job, std::uint32_t count, const EncodedShard& shard, WireText& text, cgpip_msg_Shard& out,
                std::uint64_t epoch) {
  out = {};
  out.version = kProtocolVersion;
  out.epoch = epoch;
  out.job = job;
  out.index = static_cast<std::uint32_t>(shard.index);
  out.count = count;
  text.fill(shard, out.data);
}

void to_message(const AssignmentNotice& assignment, WireText& text, cgpip_msg_Assignment& out) {
  out = {};
  out.version = kProtocolVersion;
  out.epoch = assignment.epoch;
  out.island = text.text(assignment.island);
  out.job = assignment.job;
}

void to_message(const IslandHeartbeat& heartbeat, WireText& text, cgpip_msg_IslandStatus& out, std::uint64_t epoch) {
  out = {};
  out.version = kProtocolVersion;
  out.epoch = epoch;
  out.island = text.text(heartbeat.island);
  out.job = heartbeat.job;
  out.evaluations = heartbeat.evaluations;
  out.fitness = heartbeat.fitness;
  out.speed = heartbeat.speed;
}

void to_message(const ControlRequest& request, WireText& text, cgpip_msg_ControlRequest& out) {
  out = {};
  out.version = kProtocolVersion;
  out.client = text.text(request.client);
  out.seq = request.seq;
  out.command = text.text(std::string(to_string(request.command)));
  out.job = request.job;
  out.body = text.text(request.body.dump());
  out.shards = text.shards(request.shards);
}

void to_message(const ControlReply& reply, WireText& text, cgpip_msg_ControlReply& out) {
  out = {};
  out.version = kProtocolVersion;
  out.client = text.text(reply.client);
  out.seq = reply.seq;
  out.ok = reply.ok;
  out.error = text.text(reply.error);
  out.body = text.text(reply.body.dump());
  out.shards = text.shards(reply.shards);
}

JobNotice from_message(const cgpip_msg_JobInfo& m) {
  check_version(m.version);
  JobNotice j;
  if (m.job <= 0) fail("job", std::to_string(m.job) + " is not a job id");
  j.job = m.job;
  j.epoch = m.epoch;
  j.name = name_of(m.name, "name");
  const std::string state = bounded(m.state, 16, "state");
  if (state != "running" && state != "ended") fail("state", "'" + state + "' is neither running nor ended");
  j.running = state == "running";
  j.settings = settings_of(json_of(m.settings, kMaxJsonBytes, "settings"), "settings");
  j.kind = kind_of(bounded(m.kind, 16, "kind"), "kind");
  if (m.training_shards == 0 || m.training_shards > kMaxShards)
    fail("training_shards", std::to_string(m.training_shards) + " is outside 1.." + std::to_string(kMaxShards));
  j.training_shards = m.training_shards;
  return j;
}

ShardNotice from_message(const cgpip_msg_Shard& m) {
  check_version(m.version);
  ShardNotice s;
  if (m.job <= 0) fail("job", std::to_string(m.job) + " is not a job id");
  s.job = m.job;
  s.epoch = m.epoch;
  if (m.count == 0 || m.count > kMaxShards)
    fail("count", std::to_string(m.count) + " is outside 1.." + std::to_string(kMaxShards));
  if (m.index >= m.count) fail("index", std::to_string(m.index) + " is not below the count " + std::to_string(m.count));
  s.count = m.count;
  if (m.data.validation) fail("data.validation", "validation images are not published");
  s.shard = shard_of(m.data, m.index, "data");
  return s;
}

AssignmentNotice from_message(const cgpip_msg_Assignment& m) {
  check_version(m.version);
  AssignmentNotice a;
  a.island = id_of(m.island, "island");
  if (m.job < 0) fail("job", std::to_string(m.job) + " is not a job id or 0");
  a.job = m.job;
  a.epoch = m.epoch;
  return a;
}

IslandHeartbeat from_message(const cgpip_msg_IslandStatus& m) {
  check_version(m.version);
  IslandHeartbeat h;
  h.island = id_of(m.island, "island");
  if (m.job < 0) fail("job", std::to_string(m.job) + " is not a job id or 0");
  h.job = m.job;
  h.evaluations = m.evaluations;
  h.fitness = fitness_of(m.fitness);
  // The server weighs an island by this (cluster.hpp), and also bounds it against the other islands' speeds.
  if (!possible_island_speed(m.speed))
    fail("speed", std::to_string(m.speed) + " is not in [0, " + std::to_string(kMaxIslandSpeed) + "]");
  h.speed = m.speed;
  return h;
}

ControlRequest from_message(const cgpip_msg_ControlRequest& m) {
  check_version(m.version);
  ControlRequest r;
  r.client = id_of(m.client, "client");
  r.seq = m.seq;
  r.command = command_of(bounded(m.command, 16, "command"));
  const bool needs_job = r.command == ControlCommand::cancel || r.command == ControlCommand::result;
  if (m.job < 0 || (needs_job && m.job == 0)) fail("job", std::to_string(m.job) + " is not a job id");
  r.job = m.job;
  r.body = json_of(m.body, kMaxJsonBytes, "body");
  r.shards = shards_of(m.shards);
  return r;
}

ControlReply from_message(const cgpip_msg_ControlReply& m, std::size_t body_limit) {
  check_version(m.version);
  ControlReply r;
  r.client = id_of(m.client, "client");
  r.seq = m.seq;
  r.ok = m.ok;
  r.error = bounded(m.error, kMaxJsonBytes, "error");
  r.body = json_of(m.body, body_limit, "body");
  r.shards = shards_of(m.shards);
  return r;
}

std::vector<EncodedShard> encode_dataset(const Dataset& dataset, bool with_validation) {
  std::vector<EncodedShard> out;
  for (const auto* part : {&dataset.train, &dataset.validation}) {
    if (part == &dataset.validation && !with_validation) break;
    for (const Sample& s : *part) {
      EncodedShard e;
      e.index = static_cast<std::int64_t>(out.size());
      e.validation = part == &dataset.validation;
      e.name = s.name;
      e.image_png = png_of(s.frame, s.name + " (image)");
      cv::Mat target = s.target;
      if (dataset.kind == TargetKind::image) s.target.convertTo(target, CV_8U);  // Type A targets come from 8-bit files
      e.target_png = png_of(target, s.name + " (target)");
      if (!planes_are_frames(s.frame, s.planes)) e.planes = pack_planes(s.planes);
      out.push_back(std::move(e));
    }
  }
  return out;
}

Sample decode_shard(const EncodedShard& shard, TargetKind kind, const std::string& field) {
  Sample s;
  s.name = name_of(shard.name.c_str(), field + ".name");
  s.frame = decoded(shard.image_png, field + ".image");
  if (s.frame.type() != CV_8UC1 && s.frame.type() != CV_8UC3)
    fail(field + ".image", "not an 8-bit grey or colour image");
  const cv::Mat target = decoded(shard.target_png, field + ".target");
  if (target.type() != CV_8UC1) fail(field + ".target", "not an 8-bit grey image");
  if (target.size() != s.frame.size()) fail(field + ".target", "not the size of the image");
  if (shard.planes.empty()) {
    s.planes = frame_to_planes(s.frame);
  } else {
    try {
      s.planes = unpack_planes(shard.planes, s.frame.size(), field + ".planes");
    } catch (const std::invalid_argument& e) {
      throw MessageError(e.what());
    }
  }
  if (kind == TargetKind::mask)
    s.target = target;
  else
    target.convertTo(s.target, CV_32F);
  return s;
}

// Carried planes count as the pixels they hold, so that the job's cap bounds them too.
std::uint64_t shard_pixels(const EncodedShard& shard, const std::string& field) {
  return png_header_pixels(shard.image_png, field + ".image") + shard.planes.size() / sizeof(float);
}

void check_job_pixels(std::uint64_t total, const std::string& field) {
  if (total > kMaxJobPixels)
    fail(field,
         std::to_string(total) + " pixels in all, more than a job may hold (" + std::to_string(kMaxJobPixels) + ")");
}

Dataset decode_dataset(const std::vector<EncodedShard>& shards, TargetKind kind, const std::string& name) {
  std::uint64_t pixels = 0;
  for (std::size_t i = 0; i < shards.size(); ++i)
    pixels += shard_pixels(shards[i], "shards[" + std::to_string(i) + "]");
  check_job_pixels(pixels, "shards");
  Dataset d;
  d.name = name;
  d.kind = kind;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    Sample s = decode_shard(shards[i], kind, "shards[" + std::to_string(i) + "]");
    (shards[i].validation ? d.validation : d.train).push_back(std::move(s));
  }
  if (d.train.empty()) fail("shards", "no training image");
  return d;
}

ControlRequest submit_request(const std::string& name, const JobSettings& settings, const Dataset& dataset,
                              std::optional<std::int64_t> seed_from) {
  ControlRequest r;
  r.command = ControlCommand::submit;
  r.body = {{"name", name},
            {"settings", to_json(settings)},
            {"seed_from", seed_from ? nlohmann::json(*seed_from) : nlohmann::json(nullptr)},
            {"kind", to_string(dataset.kind)}};
  r.shards = encode_dataset(dataset);
  return r;
}

SubmitRequest submit_of(const ControlRequest& request) {
  SubmitRequest s;
  s.name = name_at(request.body, "name", "body");
  s.settings = settings_of(member(request.body, "settings", "body"), "body.settings");
  if (request.body.contains("seed_from") && !request.body["seed_from"].is_null())
    s.seed_from = id_at(request.body, "seed_from", "body");
  const TargetKind kind = kind_of(text_at(request.body, "kind", "body", 16), "body.kind");
  s.dataset = decode_dataset(request.shards, kind, s.name);
  return s;
}

nlohmann::json status_body(const std::vector<JobStatus>& jobs) {
  nlohmann::json out = nlohmann::json::array();
  for (const JobStatus& j : jobs)
    out.push_back({{"id", j.id},
                   {"name", j.name},
                   {"state", to_string(j.state)},
                   {"settings", j.settings},
                   {"shards", j.shards},
                   {"evaluations", j.evaluations},
                   {"seconds", j.seconds},
                   {"best_fitness", j.best_fitness ? nlohmann::json(*j.best_fitness) : nlohmann::json(nullptr)},
                   {"training_score", j.training_score},
                   {"validation_score", j.validation_score},
                   {"rejected_claims", j.rejected_claims},
                   {"stop_reason", j.stop_reason},
                   {"islands", j.islands}});
  return out;
}

std::vector<JobStatus> status_of(const nlohmann::json& body) {
  // The lengths of the arrays are bounded by the body's size, which from_message has checked.
  if (!body.is_array()) fail("body", "not an array");
  std::vector<JobStatus> out;
  out.reserve(body.size());
  std::set<std::int64_t> seen;
  for (std::size_t i = 0; i < body.size(); ++i) {
    const std::string where = "body[" + std::to_string(i) + "]";
    const nlohmann::json& job = body[i];
    JobStatus j;
    j.id = id_at(job, "id", where);
    if (!seen.insert(j.id).second) fail(where + ".id", "job " + std::to_string(j.id) + " appears twice");
    j.name = name_at(job, "name", where);
    j.state = state_at(job, "state", where);
    j.settings = member(job, "settings", where);
    if (!j.settings.is_object()) fail(where + ".settings", "not an object");
    j.shards = count_at(job, "shards", where);
    if (j.shards > kMaxShards) fail(where + ".shards", "more than " + std::to_string(kMaxShards));
    j.evaluations = count_at(job, "evaluations", where);
    j.seconds = number_at(job, "seconds", where);
    if (j.seconds < 0) fail(where + ".seconds", "negative");
    if (!member(job, "best_fitness", where).is_null()) {
      j.best_fitness = number_at(job, "best_fitness", where);
      if (*j.best_fitness < 0) fail(where + ".best_fitness", "negative");
    }
    j.training_score = score_at(job, "training_score", where);
    j.validation_score = score_at(job, "validation_score", where);
    j.rejected_claims = count_at(job, "rejected_claims", where);
    j.stop_reason = text_at(job, "stop_reason", where, kMaxNameBytes);
    const nlohmann::json& islands = member(job, "islands", where);
    if (!islands.is_array()) fail(where + ".islands", "not an array");
    j.islands.reserve(islands.size());
    for (std::size_t k = 0; k < islands.size(); ++k) {
      const std::string field = where + ".islands[" + std::to_string(k) + "]";
      if (!islands[k].is_string()) fail(field, "not a string");
      const auto& island = islands[k].get_ref<const std::string&>();
      if (island.empty()) fail(field, "empty");
      if (island.size() > kMaxIdBytes) fail(field, "longer than " + std::to_string(kMaxIdBytes) + " bytes");
      j.islands.push_back(island);
    }
    out.push_back(std::move(j));
  }
  return out;
}

nlohmann::json result_body(const JobResult& r) {
  nlohmann::json history = nlohmann::json::array();
  for (const SyncRecord& h : r.history)
    history.push_back({{"seconds", h.seconds},
                       {"evaluations", h.evaluations},
                       {"island", h.island},
                       {"claimed_fitness", h.claimed_fitness},
                       {"best_fitness", h.best_fitness},
                       {"validation", h.validation},
                       {"improved", h.improved}});
  const auto best_json = [](const StoredBest& b) {
    return nlohmann::json{{"genome", genome_to_json(b.genome).dump()},
                          {"fitness", b.fitness},
                          {"evaluations", b.evaluations},
                          {"seconds", b.seconds}};
  };
  nlohmann::json best = r.best ? best_json(*r.best) : nlohmann::json(nullptr);
  nlohmann::json front = nlohmann::json::array();
  for (const StoredBest& b : r.front) front.push_back(best_json(b));
  return {{"record",
           {{"id", r.record.id},
            {"name", r.record.name},
            {"state", to_string(r.record.state)},
            {"settings", r.record.settings},
            {"shards", r.record.shards}}},
          {"settings", to_json(r.settings)},
          {"kind", to_string(r.dataset.kind)},
          {"progress",
           {{"evaluations", r.progress.evaluations},
            {"seconds", r.progress.seconds},
            {"rejected_claims", r.progress.rejected_claims},
            {"stop_reason", r.progress.stop_reason},
            {"training_score", r.progress.training_score},
            {"validation_score", r.progress.validation_score}}},
          {"best", best},
          {"front", front},
          {"history", history}};
}

JobResult result_of(const ControlReply& reply) {
  const nlohmann::json& body = reply.body;
  JobResult r;
  const nlohmann::json& record = member(body, "record", "body");
  r.record.id = id_at(record, "id", "body.record");
  r.record.name = name_at(record, "name", "body.record");
  r.record.state = state_at(record, "state", "body.record");
  r.record.settings = member(record, "settings", "body.record");
  r.record.shards = count_at(record, "shards", "body.record");
  r.settings = settings_of(member(body, "settings", "body"), "body.settings");
  const nlohmann::json& progress = member(body, "progress", "body");
  r.progress.evaluations = count_at(progress, "evaluations", "body.progress");
  r.progress.seconds = number_at(progress, "seconds", "body.progress");
  r.progress.rejected_claims = count_at(progress, "rejected_claims", "body.progress");
  r.progress.stop_reason = text_at(progress, "stop_reason", "body.progress", kMaxNameBytes);
  r.progress.training_score = score_at(progress, "training_score", "body.progress");
  r.progress.validation_score = score_at(progress, "validation_score", "body.progress");
  const auto best_at = [](const nlohmann::json& j, const std::string& where) {
    StoredBest b;
    const std::string genome = text_at(j, "genome", where, kMaxGenomeBytes);
    try {
      b.genome = detail::genome_of(genome.c_str());
    } catch (const MessageError& e) {
      fail(where, e.what());
    }
    b.fitness = fitness_of(number_at(j, "fitness", where));
    b.evaluations = count_at(j, "evaluations", where);
    b.seconds = number_at(j, "seconds", where);
    return b;
  };
  const nlohmann::json& best = member(body, "best", "body");
  if (!best.is_null()) r.best = best_at(best, "body.best");
  // Absent from a server before fronts: no front.
  if (body.contains("front")) {
    const nlohmann::json& front = body.at("front");
    if (!front.is_array()) fail("body.front", "not an array");
    if (front.size() > ParetoFront::kDefaultCapacity)
      fail("body.front", std::to_string(front.size()) + " points, more than a front holds (" +
                             std::to_string(ParetoFront::kDefaultCapacity) + ")");
    for (std::size_t i = 0; i < front.size(); ++i)
      r.front.push_back(best_at(front[i], "body.front[" + std::to_string(i) + "]"));
  }
  const nlohmann::json& history = member(body, "history", "body");
  if (!history.is_array()) fail("body.history", "not an array");
  r.history.reserve(history.size());
  for (std::size_t i = 0; i < history.size(); ++i) {
    const std::string where = "body.history[" + std::to_string(i) + "]";
    const nlohmann::json& row = history[i];
    SyncRecord h;
    h.seconds = number_at(row, "seconds", where);
    h.evaluations = count_at(row, "evaluations", where);
    h.island = text_at(row, "island", where, kMaxIdBytes);
    h.claimed_fitness = number_at(row, "claimed_fitness", where);
    h.best_fitness = number_at(row, "best_fitness", where);
    h.validation = score_at(row, "validation", where);
    h.improved = flag_at(row, "improved", where);
    r.history.push_back(std::move(h));
  }
  const TargetKind kind = kind_of(text_at(body, "kind", "body", 16), "body.kind");
  r.dataset = decode_dataset(reply.shards, kind, r.record.name);
  return r;
}

}  // namespace cgpip::transport
