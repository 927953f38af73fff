#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <functional>

#include <opencv2/imgcodecs.hpp>

#include "cgpip/genome/genome_json.hpp"
#include "cgpip/island/island_speed.hpp"
#include "cgpip/transport/cluster_messages.hpp"
#include "support/demo_samples.hpp"

using namespace cgpip;
using namespace cgpip::transport;

namespace {

Dataset demo_dataset(TargetKind kind = TargetKind::mask) {
  Dataset d;
  d.name = "demo";
  d.kind = kind;
  d.train = test::demo_samples(0, 2, {64, 48});
  d.validation = test::demo_samples(5, 1, {64, 48});
  if (kind == TargetKind::image)
    for (auto* part : {&d.train, &d.validation})
      for (Sample& s : *part) {
        s.planes[0].convertTo(s.target, CV_32F);  // a grey target image, 0..255
      }
  return d;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(cv::Mat(a != b).reshape(1)) == 0;
}

ControlRequest received(ControlRequest sent) {
  sent.client = "ctl-test";
  WireText text;
  cgpip_msg_ControlRequest m;
  to_message(sent, text, m);
  return from_message(m);
}

JobResult some_result() {
  Rng rng(4);
  JobResult r;
  r.record = {9, "cells", JobState::done, to_json(JobSettings{}), 3};
  r.settings.graph_length = 20;
  r.progress = {400, 1.5, 2, "max evaluations", 0.8, 0.6};
  r.best = StoredBest{random_genome(20, 7, rng), 0.1875, 320, 1.25};
  r.history = {{0.5, 40, "a-0", 0.5, 0.5, 0.25, true}, {1.0, 80, "a-1", 0.3, 0.1875, 0.5, true}};
  r.front = {StoredBest{random_genome(20, 7, rng), 0.5, 40, 0.5}, *r.best};
  r.dataset = demo_dataset();
  return r;
}

std::vector<JobStatus> some_status() {
  JobStatus a;
  a.id = 3;
  a.name = "cells";
  a.state = JobState::running;
  a.settings = to_json(JobSettings{});
  a.shards = 5;
  a.evaluations = 1240;
  a.seconds = 12.75;
  a.best_fitness = 0.1875;
  a.training_score = 0.8125;
  a.validation_score = std::nan("");  // no validation images
  a.rejected_claims = 2;
  a.islands = {"host-a/0", "host-b/3"};
  JobStatus b;
  b.id = 4;
  b.name = "cups";
  b.state = JobState::failed;
  b.settings = {{"graph_length", 0}};  // what made it fail
  b.stop_reason = "evaluation budget spent";
  return {a, b};
}

std::vector<JobStatus> status_through(const nlohmann::json& body) {
  ControlReply reply{"ctl-1", 2, true, "", body, {}};
  WireText text;
  cgpip_msg_ControlReply m;
  to_message(reply, text, m);
  return status_of(from_message(m).body);
}

}  // namespace

TEST_CASE("job status survives the status reply, and its JSON is what `cgpip status --json` always printed") {
  const std::vector<JobStatus> sent = some_status();
  const nlohmann::json body = status_body(sent);
  // Scripts read these keys and values; the text is pinned here so that they keep working.
  CHECK(
      body.dump() ==
      R"([{"best_fitness":0.1875,"evaluations":1240,"id":3,"islands":["host-a/0","host-b/3"],"name":"cells",)"
      R"("rejected_claims":2,"seconds":12.75,"settings":)" +
          to_json(JobSettings{}).dump() +
          R"(,"shards":5,"state":"running","stop_reason":"","training_score":0.8125,"validation_score":null},)"
          R"({"best_fitness":null,"evaluations":0,"id":4,"islands":[],"name":"cups","rejected_claims":0,"seconds":0.0,)"
          R"("settings":{"graph_length":0},"shards":0,"state":"failed","stop_reason":"evaluation budget spent",)"
          R"("training_score":0.0,"validation_score":0.0}])");
  const std::vector<JobStatus> back = status_through(body);
  REQUIRE(back.size() == 2);
  CHECK(back[0].id == 3);
  CHECK(back[0].name == "cells");
  CHECK(back[0].state == JobState::running);
  CHECK(back[0].settings == sent[0].settings);
  CHECK(back[0].shards == 5);
  CHECK(back[0].evaluations == 1240);
  CHECK(back[0].seconds == 12.75);
  CHECK(back[0].best_fitness == 0.1875);
  CHECK(back[0].training_score == 0.8125);
  CHECK(std::isnan(back[0].validation_score));
  CHECK(back[0].rejected_claims == 2);
  CHECK(back[0].islands == sent[0].islands);
  CHECK(back[1].state == JobState::failed);
  CHECK_FALSE(back[1].best_fitness);
  CHECK(back[1].stop_reason == "evaluation budget spent");
  CHECK(back[1].islands.empty());
  CHECK(status_body(back).dump() == body.dump());  // as text: NaN is null there, and NaN != NaN
  CHECK(status_through(nlohmann::json::array()).empty());
}

TEST_CASE("a malformed status reply is refused with the field named and nothing of what it held") {
  // As received: parsed from text, where a NaN score is null.
  const nlohmann::json good = nlohmann::json::parse(status_body(some_status()).dump());
  const std::string secret = "FORGED-7f3a";  // must never reach an error message
  auto refusal = [&](const std::function<void(nlohmann::json&)>& spoil) {
    nlohmann::json body = good;
    spoil(body);
    try {
      status_of(body);
    } catch (const MessageError& e) {
      CHECK_THAT(std::string(e.what()), !Catch::Contains(secret));
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK(refusal([&](auto& b) { b = {{"jobs", secret}}; }) == "body: not an array");
  CHECK(refusal([&](auto& b) { b[1] = secret; }) == "body[1]: not an object");
  CHECK(refusal([&](auto& b) { b[0].erase("id"); }) == "body[0].id: missing");
  CHECK(refusal([&](auto& b) { b[0]["id"] = 0; }) == "body[0].id: not a job id");
  CHECK(refusal([&](auto& b) { b[1]["id"] = 3; }) == "body[1].id: job 3 appears twice");
  CHECK(refusal([&](auto& b) { b[0]["name"] = secret + "/x"; }) ==
        "body[0].name: contains a path separator or a control character");
  CHECK(refusal([&](auto& b) { b[0]["name"] = std::string(kMaxNameBytes + 1, 'n'); }) ==
        "body[0].name: longer than " + std::to_string(kMaxNameBytes) + " bytes");
  CHECK(refusal([&](auto& b) { b[0]["state"] = "paused"; }) ==
        "body[0].state: not a job state (queued, running, done, cancelled or failed)");
  CHECK(refusal([&](auto& b) { b[0]["state"] = 1; }) == "body[0].state: not a string");
  CHECK(refusal([&](auto& b) { b[0]["settings"] = secret; }) == "body[0].settings: not an object");
  CHECK(refusal([&](auto& b) { b[0]["shards"] = kMaxShards + 1; }) == "body[0].shards: more than 1000");
  CHECK(refusal([&](auto& b) { b[0]["shards"] = -1; }) == "body[0].shards: not a count");
  CHECK(refusal([&](auto& b) { b[0]["evaluations"] = 1.5; }) == "body[0].evaluations: not a count");
  CHECK(refusal([&](auto& b) { b[0]["seconds"] = secret; }) == "body[0].seconds: not a finite number");
  CHECK(refusal([&](auto& b) { b[0]["seconds"] = -1.0; }) == "body[0].seconds: negative");
  CHECK(refusal([&](auto& b) { b[0]["best_fitness"] = -0.5; }) == "body[0].best_fitness: negative");
  CHECK(refusal([&](auto& b) { b[0]["best_fitness"] = "0.5"; }) == "body[0].best_fitness: not a finite number");
  CHECK(refusal([&](auto& b) { b[1].erase("training_score"); }) == "body[1].training_score: missing");
  CHECK(refusal([&](auto& b) { b[1]["validation_score"] = true; }) == "body[1].validation_score: not a finite number");
  CHECK(refusal([&](auto& b) { b[0]["rejected_claims"] = -2; }) == "body[0].rejected_claims: not a count");
  CHECK(refusal([&](auto& b) { b[0]["stop_reason"] = std::string(kMaxNameBytes + 1, 'r'); }) ==
        "body[0].stop_reason: longer than " + std::to_string(kMaxNameBytes) + " bytes");
  CHECK(refusal([&](auto& b) { b[0]["islands"] = secret; }) == "body[0].islands: not an array");
  CHECK(refusal([&](auto& b) { b[0]["islands"][1] = 7; }) == "body[0].islands[1]: not a string");
  CHECK(refusal([&](auto& b) { b[0]["islands"][1] = ""; }) == "body[0].islands[1]: empty");
  CHECK(refusal([&](auto& b) { b[0]["islands"][0] = std::string(kMaxIdBytes + 1, 'i'); }) ==
        "body[0].islands[0]: longer than " + std::to_string(kMaxIdBytes) + " bytes");
  CHECK(refusal([](auto&) {}) == "accepted");
}

TEST_CASE("job, shard, assignment and heartbeat messages round-trip") {
  JobNotice job{12, "cells", true, JobSettings{}, TargetKind::image, 3};
  job.settings.graph_length = 33;
  WireText text;
  cgpip_msg_JobInfo jm;
  to_message(job, text, jm);
  const JobNotice j = from_message(jm);
  CHECK(j.job == 12);
  CHECK(j.name == "cells");
  CHECK(j.running);
  CHECK(j.settings.graph_length == 33);
  CHECK(j.kind == TargetKind::image);
  CHECK(j.training_shards == 3);

  const std::vector<EncodedShard> shards = encode_dataset(demo_dataset(), false);
  REQUIRE(shards.size() == 2);
  cgpip_msg_Shard sm;
  to_message(12, 2, shards[1], text, sm);
  const ShardNotice s = from_message(sm);
  CHECK(s.job == 12);
  CHECK(s.count == 2);
  CHECK(s.shard.index == 1);
  CHECK(s.shard.name == shards[1].name);
  CHECK(s.shard.image_png == shards[1].image_png);
  CHECK(s.shard.target_png == shards[1].target_png);

  cgpip_msg_Assignment am;
  to_message(AssignmentNotice{"host/island-1", 12}, text, am);
  CHECK(from_message(am).island == "host/island-1");
  CHECK(from_message(am).job == 12);

  cgpip_msg_IslandStatus hm;
  to_message(IslandHeartbeat{"host/island-1", 12, 4000, 0.25, 1.75}, text, hm);
  const IslandHeartbeat h = from_message(hm);
  CHECK(h.island == "host/island-1");
  CHECK(h.evaluations == 4000);
  CHECK(h.fitness == 0.25);
  CHECK(h.speed == 1.75);
}

TEST_CASE("a dataset survives the submit request, Type A and Type B") {
  for (const TargetKind kind : {TargetKind::mask, TargetKind::image}) {
    const Dataset d = demo_dataset(kind);
    JobSettings settings;
    settings.fitness = kind == TargetKind::mask ? FitnessType::mcc : FitnessType::mae;
    settings.stop.max_evaluations = 400;
    const SubmitRequest s = submit_of(received(submit_request("cells", settings, d, 3)));
    CHECK(s.name == "cells");
    CHECK(s.seed_from == 3);
    CHECK(s.settings.fitness == settings.fitness);
    CHECK(s.settings.stop.max_evaluations == 400);
    CHECK(s.dataset.kind == kind);
    REQUIRE(s.dataset.train.size() == 2);
    REQUIRE(s.dataset.validation.size() == 1);
    for (std::size_t i = 0; i < 2; ++i) {
      CHECK(s.dataset.train[i].name == d.train[i].name);
      CHECK(same(s.dataset.train[i].frame, d.train[i].frame));
      CHECK(s.dataset.train[i].planes.size() == 7);
      CHECK(same(s.dataset.train[i].planes[3], d.train[i].planes[3]));
      cv::Mat expected = d.train[i].target;
      if (kind == TargetKind::image) d.train[i].target.convertTo(expected, CV_8U), expected.convertTo(expected, CV_32F);
      CHECK(same(s.dataset.train[i].target, expected));
    }
  }
}

// The pages of a multi-page TIFF are the planes; the frame (its first page) cannot make them again.
Dataset paged_dataset() {
  Dataset d = demo_dataset();
  cv::RNG rng(3);
  for (auto* part : {&d.train, &d.validation})
    for (Sample& s : *part) {
      s.planes.clear();
      for (int p = 0; p < 3; ++p) {
        cv::Mat plane(s.frame.size(), CV_32FC1);
        rng.fill(plane, cv::RNG::UNIFORM, 0.0, 255.0);  // fractional values, as a resized 16-bit page has
        s.planes.push_back(plane);
      }
    }
  return d;
}

TEST_CASE("the planes of a multi-page image survive the submit request bit for bit, and bad ones are refused") {
  const Dataset d = paged_dataset();
  JobSettings settings;
  settings.stop.max_evaluations = 400;
  const SubmitRequest s = submit_of(received(submit_request("pages", settings, d, std::nullopt)));
  REQUIRE(s.dataset.train.size() == d.train.size());
  for (std::size_t i = 0; i < d.train.size(); ++i) {
    REQUIRE(s.dataset.train[i].planes.size() == 3);
    for (int p = 0; p < 3; ++p) CHECK(same(s.dataset.train[i].planes[p], d.train[i].planes[p]));
  }
  // A frame's own 7 planes are not carried twice.
  for (const EncodedShard& e : encode_dataset(demo_dataset())) CHECK(e.planes.empty());

  std::vector<EncodedShard> shards = encode_dataset(d);
  const auto refusal = [&](const std::function<void(EncodedShard&)>& spoil) {
    EncodedShard e = shards.front();
    spoil(e);
    try {
      decode_shard(e, TargetKind::mask, "shards[0]");
    } catch (const MessageError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  CHECK_THAT(refusal([](EncodedShard& e) { e.planes.pop_back(); }),
             Catch::Contains("shards[0].planes") && Catch::Contains("are not 1 to 64 planes"));
  CHECK_THAT(refusal([](EncodedShard& e) { e.planes.resize(e.planes.size() * 30); }), Catch::Contains("planes"));
  CHECK_THAT(refusal([](EncodedShard& e) {
               const float nan = std::nanf("");
               std::memcpy(e.planes.data() + 8, &nan, sizeof nan);
             }),
             Catch::Contains("not finite"));
}

TEST_CASE("a job result survives the result reply") {
  const JobResult r = some_result();
  ControlReply reply{"ctl-1", 4, true, "", result_body(r), encode_dataset(r.dataset)};
  WireText text;
  cgpip_msg_ControlReply m;
  to_message(reply, text, m);
  const JobResult back = result_of(from_message(m, kMaxResultBodyBytes));
  CHECK(back.record.id == 9);
  CHECK(back.record.name == "cells");
  CHECK(back.record.state == JobState::done);
  CHECK(back.record.shards == 3);
  CHECK(back.settings.graph_length == 20);
  CHECK(back.progress.evaluations == 400);
  CHECK(back.progress.stop_reason == "max evaluations");
  CHECK(back.progress.validation_score == 0.6);
  REQUIRE(back.best);
  CHECK(back.best->genome == r.best->genome);
  CHECK(back.best->fitness == 0.1875);
  CHECK(back.best->evaluations == 320);
  REQUIRE(back.history.size() == 2);
  CHECK(back.history[1].island == "a-1");
  CHECK(back.history[1].best_fitness == 0.1875);
  CHECK(back.history[1].improved);
  REQUIRE(back.front.size() == 2);
  CHECK(back.front[0].genome == r.front[0].genome);
  CHECK(back.front[0].evaluations == 40);
  CHECK(back.front[1].genome == r.best->genome);
  CHECK(back.front[1].fitness == 0.1875);
  CHECK(back.dataset.train.size() == 2);
  CHECK(back.dataset.validation.size() == 1);
  CHECK(same(back.dataset.validation[0].target, r.dataset.validation[0].target));
}

TEST_CASE("malformed cluster messages are refused with the field named") {
  WireText text;
  const std::vector<EncodedShard> shards = encode_dataset(demo_dataset(), false);

  SECTION("job notices") {
    cgpip_msg_JobInfo m;
    to_message(JobNotice{3, "cells", true, JobSettings{}, TargetKind::mask, 2}, text, m);
    cgpip_msg_JobInfo bad = m;
    bad.version = 7;
    CHECK_THROWS_WITH(from_message(bad), Catch::Contains("protocol version 7"));
    bad = m;
    bad.job = 0;
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("job:"));
    bad = m;
    bad.state = text.text("paused");
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("state:"));
    bad = m;
    bad.settings = text.text("{\"graph_length\": 0}");
    CHECK_THROWS_WITH(from_message(bad), Catch::Contains("settings") && Catch::Contains("graph_length"));
    bad.settings = text.text("{\"graph_length\": ");
    CHECK_THROWS_WITH(from_message(bad), Catch::Contains("settings: not valid JSON"));
    // Deep nesting in a value that the settings reader would show in its error: refused while parsing, where
    // before it parsed and then overflowed the stack in that error's dump().
    const std::size_t levels = (kMaxJsonBytes - 64) / 2;
    bad.settings = text.text("{\"fitness\": " + std::string(levels, '[') + std::string(levels, ']') + "}");
    CHECK_THROWS_WITH(from_message(bad), Catch::Contains("settings: nested deeper than"));
    bad.settings = text.text(std::string(kMaxJsonBytes + 1, ' '));
    CHECK_THROWS_WITH(from_message(bad), Catch::Contains("settings: longer than"));
    bad = m;
    bad.kind = text.text("video");
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("kind:"));
    bad = m;
    bad.training_shards = 0;
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("training_shards:"));
    bad.training_shards = kMaxShards + 1;
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("training_shards:"));
    bad = m;
    bad.name = nullptr;
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("name: missing"));
    bad.name = text.text(std::string(kMaxNameBytes + 1, 'n'));
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("name: longer than"));
    bad.name = text.text("../etc");
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("name:"));
  }

  SECTION("shards") {
    cgpip_msg_Shard m;
    to_message(3, 2, shards[0], text, m);
    cgpip_msg_Shard bad = m;
    bad.index = 2;
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("index:"));
    bad = m;
    bad.count = 0;
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("count:"));
    bad.count = kMaxShards + 1;
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("count:"));
    bad = m;
    bad.job = -1;
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("job:"));
    bad = m;
    bad.data.validation = true;
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("data.validation:"));
    bad = m;
    bad.data.image._length = 0;
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("data.image: empty"));
    bad.data.image._length = kMaxPngBytes + 1;  // the length is checked before a byte is read
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("data.image: larger than"));
    bad = m;
    bad.data.target._buffer = nullptr;
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("data.target: missing"));
    bad = m;
    bad.data.name = text.text("a/b");
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("data.name:"));
  }

  SECTION("assignments and heartbeats") {
    cgpip_msg_Assignment a;
    to_message(AssignmentNotice{"i-1", 3}, text, a);
    cgpip_msg_Assignment bad_a = a;
    bad_a.job = -3;
    CHECK_THROWS_WITH(from_message(bad_a), Catch::StartsWith("job:"));
    bad_a = a;
    bad_a.island = text.text("");
    CHECK_THROWS_WITH(from_message(bad_a), Catch::StartsWith("island: empty"));
    bad_a.island = text.text(std::string(kMaxIdBytes + 1, 'i'));
    CHECK_THROWS_WITH(from_message(bad_a), Catch::StartsWith("island: longer than"));

    cgpip_msg_IslandStatus h;
    to_message(IslandHeartbeat{"i-1", 3, 10, 0.5}, text, h);
    cgpip_msg_IslandStatus bad_h = h;
    bad_h.version = 0;
    CHECK_THROWS_WITH(from_message(bad_h), Catch::Contains("protocol version 0"));
    bad_h = h;
    bad_h.fitness = std::nan("");
    CHECK_THROWS_WITH(from_message(bad_h), Catch::Contains("fitness"));
    bad_h = h;
    bad_h.island = nullptr;
    CHECK_THROWS_WITH(from_message(bad_h), Catch::StartsWith("island: missing"));
    // The server weighs islands by their speed: a peer must not claim to be worth the whole cluster.
    for (const double speed : {-1.0, std::nan(""), HUGE_VAL, kMaxIslandSpeed * 2}) {
      bad_h = h;
      bad_h.speed = speed;
      CHECK_THROWS_WITH(from_message(bad_h), Catch::StartsWith("speed:"));
    }
    bad_h = h;
    bad_h.speed = kMaxIslandSpeed;
    CHECK(from_message(bad_h).speed == kMaxIslandSpeed);
  }

  SECTION("control requests") {
    ControlRequest r;
    r.client = "ctl-1";
    r.seq = 1;
    r.command = ControlCommand::cancel;
    r.job = 4;
    cgpip_msg_ControlRequest m;
    to_message(r, text, m);
    CHECK(from_message(m).job == 4);
    cgpip_msg_ControlRequest bad = m;
    bad.command = text.text("reboot");
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("command:"));
    bad = m;
    bad.job = 0;
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("job:"));
    bad = m;
    bad.client = text.text(std::string(kMaxIdBytes + 1, 'c'));
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("client: longer than"));
    bad = m;
    bad.body = text.text("{\"a\": [1, 2");
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("body: not valid JSON"));
    bad.body = text.text(std::string(kMaxJsonBytes + 1, ' '));
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("body: longer than"));

    // Sequence lengths are checked before anything in them is read.
    std::vector<cgpip_msg_ShardData> many(kMaxShards + 1);
    bad = m;
    bad.shards._buffer = many.data();
    bad.shards._length = static_cast<std::uint32_t>(many.size());
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("shards:") && Catch::Contains("more than 1000"));
    std::vector<cgpip_msg_ShardData> big(17);
    for (auto& s : big) s.image._length = static_cast<std::uint32_t>(kMaxPngBytes);
    bad.shards._buffer = big.data();
    bad.shards._length = static_cast<std::uint32_t>(big.size());
    CHECK_THROWS_WITH(from_message(bad), Catch::StartsWith("shards: more than"));
  }

  SECTION("submit requests") {
    JobSettings settings;
    const ControlRequest good = submit_request("cells", settings, demo_dataset(), std::nullopt);
    CHECK_NOTHROW(submit_of(received(good)));

    ControlRequest r = good;
    r.body["settings"]["graph_length"] = -5;
    CHECK_THROWS_WITH(submit_of(received(r)), Catch::StartsWith("body.settings:") && Catch::Contains("graph_length"));
    r = good;
    r.body["settings"]["fitness"] = "psnr";
    CHECK_THROWS_WITH(submit_of(received(r)), Catch::StartsWith("body.settings:") && Catch::Contains("fitness"));
    r = good;
    r.body.erase("name");
    CHECK_THROWS_WITH(submit_of(received(r)), Catch::StartsWith("body.name: missing"));
    r = good;
    r.body["seed_from"] = -2;
    CHECK_THROWS_WITH(submit_of(received(r)), Catch::StartsWith("body.seed_from:"));
    r = good;
    r.body["kind"] = 3;
    CHECK_THROWS_WITH(submit_of(received(r)), Catch::StartsWith("body.kind: not a string"));

    r = good;
    r.shards[1].image_png.resize(r.shards[1].image_png.size() / 2);  // truncated
    CHECK_THROWS_WITH(submit_of(received(r)), Catch::StartsWith("shards[1].image: not a decodable"));
    r = good;
    r.shards[0].target_png.assign(100, 0x42);
    CHECK_THROWS_WITH(submit_of(received(r)), Catch::StartsWith("shards[0].target: not a PNG"));
    r = good;
    r.shards[0].image_png[16] = 0x7f;  // a header that claims about 2 billion columns
    CHECK_THROWS_WITH(submit_of(received(r)), Catch::StartsWith("shards[0].image:") && Catch::Contains("pixels"));
    r = good;
    cv::Mat small(8, 8, CV_8UC1, cv::Scalar(255));
    cv::imencode(".png", small, r.shards[0].target_png);
    CHECK_THROWS_WITH(submit_of(received(r)), Catch::StartsWith("shards[0].target: not the size"));
    r = good;
    cv::Mat colour_target(48, 64, CV_8UC3, cv::Scalar(1, 2, 3));
    cv::imencode(".png", colour_target, r.shards[0].target_png);
    CHECK_THROWS_WITH(submit_of(received(r)), Catch::StartsWith("shards[0].target: not an 8-bit grey"));
    r = good;
    cv::Mat deep(48, 64, CV_16UC1, cv::Scalar(1000));
    cv::imencode(".png", deep, r.shards[0].image_png);
    CHECK_THROWS_WITH(submit_of(received(r)), Catch::StartsWith("shards[0].image: not an 8-bit"));
    r = good;
    for (EncodedShard& s : r.shards) s.validation = true;
    CHECK_THROWS_WITH(submit_of(received(r)), Catch::StartsWith("shards: no training image"));
  }

  SECTION("result replies") {
    const JobResult result = some_result();
    ControlReply good{"ctl-1", 4, true, "", result_body(result), encode_dataset(result.dataset)};
    auto through = [&](const ControlReply& r, std::size_t limit = kMaxResultBodyBytes) {
      WireText t;
      cgpip_msg_ControlReply m;
      to_message(r, t, m);
      return result_of(from_message(m, limit));
    };
    CHECK_NOTHROW(through(good));

    ControlReply r = good;
    Genome out_of_range = result.best->genome;
    out_of_range.nodes[3].params.p1 = 99;
    r.body["best"]["genome"] = genome_to_json(out_of_range).dump();
    CHECK_THROWS_WITH(through(r), Catch::StartsWith("body.best:") && Catch::Contains("nodes[3].p1"));
    r.body["best"]["genome"] = std::string(kMaxGenomeBytes + 1, ' ');
    CHECK_THROWS_WITH(through(r), Catch::StartsWith("body.best.genome: longer than"));
    r = good;
    r.body["best"]["fitness"] = -1.0;
    CHECK_THROWS_WITH(through(r), Catch::Contains("fitness"));
    r = good;
    r.body["front"][1]["genome"] = genome_to_json(out_of_range).dump();
    CHECK_THROWS_WITH(through(r), Catch::StartsWith("body.front[1]:") && Catch::Contains("nodes[3].p1"));
    r = good;
    for (std::size_t k = 0; k < ParetoFront::kDefaultCapacity; ++k) r.body["front"].push_back(r.body["front"][0]);
    CHECK_THROWS_WITH(through(r), Catch::StartsWith("body.front: 34 points, more than a front holds (32)"));
    r = good;
    r.body["front"] = "none";
    CHECK_THROWS_WITH(through(r), Catch::Equals("body.front: not an array"));
    r = good;
    r.body.erase("front");  // a server from before fronts
    CHECK(through(r).front.empty());
    r = good;
    r.body["history"][1]["evaluations"] = -4;
    CHECK_THROWS_WITH(through(r), Catch::StartsWith("body.history[1].evaluations: not a count"));
    r = good;
    r.body["progress"].erase("seconds");
    CHECK_THROWS_WITH(through(r), Catch::StartsWith("body.progress.seconds: missing"));
    r = good;
    r.body["record"]["state"] = "paused";
    CHECK_THROWS_WITH(through(r),
                      Catch::Equals("body.record.state: not a job state (queued, running, done, cancelled or failed)"));
    r.body["record"]["state"] = std::string(17, 'x');
    CHECK_THROWS_WITH(through(r), Catch::StartsWith("body.record.state: longer than 16 bytes"));
    r = good;
    r.body["pad"] = std::string(kMaxJsonBytes, 'x');
    CHECK_THROWS_WITH(through(r, kMaxJsonBytes), Catch::StartsWith("body: longer than"));
    CHECK_NOTHROW(through(r));
  }
}
