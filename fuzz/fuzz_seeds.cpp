// Writes the seed corpora of the cluster and genome fuzzers from real messages and genomes: every message
// type as cgpip itself writes it (a submit of real images, status, cancel, result, syncs, job notices,
// shards, assignments, heartbeats, replies), and detectors of each endpoint. Usage: fuzz_seeds DIR.

#include <filesystem>
#include <fstream>
#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "cdr_sample.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/transport/cluster_messages.hpp"
#include "cgpip/transport/messages.hpp"
#include "cluster_topics.hpp"
#include "fuzz_images.hpp"

using namespace cgpip;
using namespace cgpip::transport;
namespace fs = std::filesystem;
using cgpip::fuzz::Topic;

namespace {

void write(const fs::path& dir, const std::string& name, Topic topic, const std::string& cdr) {
  std::ofstream out(dir / name, std::ios::binary);
  out.put(static_cast<char>(topic));
  out << cdr;
}

template <typename Message>
std::string cdr(Topic topic, const Message& m) {
  return fuzz::to_cdr(*fuzz::kTopics[static_cast<std::size_t>(topic)], &m);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_seeds DIR\n";
    return 2;
  }
  const fs::path cluster = fs::path(argv[1]) / "cluster_messages", genomes = fs::path(argv[1]) / "genome";
  fs::create_directories(cluster);
  fs::create_directories(genomes);
  const Dataset d = fuzz::random_dataset({16, 12}, 3);
  JobSettings settings;
  settings.graph_length = 10;
  Rng rng(11);
  int n = 0;
  auto next = [&](const char* what) { return std::to_string(n++) + "_" + what; };

  {
    WireText text;
    cgpip_msg_ControlRequest m;
    ControlRequest submit = submit_request("seed", settings, d, std::nullopt);
    submit.client = "seed-client";
    to_message(submit, text, m);
    write(cluster, next("submit"), Topic::control_request, cdr(Topic::control_request, m));
    for (const ControlCommand c : {ControlCommand::status, ControlCommand::cancel, ControlCommand::result}) {
      ControlRequest r;
      r.client = "seed-client";
      r.command = c;
      r.job = 1;
      to_message(r, text, m);
      write(cluster, next(std::string(to_string(c)).c_str()), Topic::control_request, cdr(Topic::control_request, m));
    }
    ControlReply reply;
    reply.client = "seed-client";
    reply.body = {{"job", 1}};
    cgpip_msg_ControlReply rm;
    to_message(reply, text, rm);
    write(cluster, next("reply"), Topic::control_reply, cdr(Topic::control_reply, rm));
  }
  for (const int planes : {7, 3}) {
    MessageText text;
    cgpip_msg_SyncRequest m;
    to_message(SyncRequest{"seed-island", random_genome(10, planes, rng), 0.5, 40}, 1, 1, text, m);
    write(cluster, next("sync"), Topic::sync_request, cdr(Topic::sync_request, m));
    SyncReply reply;
    reply.better = random_genome(10, 7, rng);
    reply.better_fitness = 0.25;
    cgpip_msg_SyncReply rm;
    to_message(reply, 1, "seed-island", 1, text, rm);
    write(cluster, next("sync_reply"), Topic::sync_reply, cdr(Topic::sync_reply, rm));
  }
  {
    WireText text;
    cgpip_msg_JobInfo j;
    to_message(JobNotice{1, "seed", true, settings, TargetKind::mask, 2}, text, j);
    write(cluster, next("job"), Topic::job, cdr(Topic::job, j));
    const std::vector<EncodedShard> shards = encode_dataset(d, false);
    cgpip_msg_Shard s;
    to_message(1, 2, shards[0], text, s);
    write(cluster, next("shard"), Topic::shard, cdr(Topic::shard, s));
    cgpip_msg_Assignment a;
    to_message(AssignmentNotice{"seed-island", 1}, text, a);
    write(cluster, next("assignment"), Topic::assignment, cdr(Topic::assignment, a));
    cgpip_msg_IslandStatus h;
    to_message(IslandHeartbeat{"seed-island", 1, 400, 0.5}, text, h);
    write(cluster, next("heartbeat"), Topic::island, cdr(Topic::island, h));
  }
  // Detectors of each endpoint and both polarities, as best.json holds them.
  for (int i = 0; i < 6; ++i) {
    Detector det;
    det.genome = random_genome(20, 7, rng, i % 2 == 1 ? EndpointKinds::all() : EndpointKinds::thesis());
    det.inverted = i % 3 == 0;
    save_detector(genomes / ("detector" + std::to_string(i) + ".json"), det);
  }
  // A vote of three, as `cgpip train` writes best.json by default.
  Vote vote;
  for (int i = 0; i < 3; ++i) {
    Detector det;
    det.genome = random_genome(12, 7, rng, EndpointKinds::all());
    det.inverted = i == 1;
    vote.members.push_back(det);
  }
  vote.quorum = 2;
  save_vote(genomes / "vote.json", vote);
  // Small images of every format and layout the header reader knows (fuzz_image_header).
  const fs::path images = fs::path(argv[1]) / "image_header";
  fs::create_directories(images);
  const std::vector<Sample> pictures = fuzz::random_samples(1, {24, 16}, 3);
  int pictures_written = 0;
  for (const char* ext : {".png", ".jpg", ".bmp", ".tiff"}) {
    for (const cv::Mat& m : {pictures[0].frame, pictures[0].target}) {
      std::vector<unsigned char> bytes;
      if (!cv::imencode(ext, m, bytes)) continue;
      std::ofstream(images / ("image" + std::to_string(pictures_written++) + ext), std::ios::binary)
          .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    }
  }
  std::cout << n << " cluster messages in " << cluster.string() << ", 6 detectors and a vote in " << genomes.string()
            << ", " << pictures_written << " images in " << images.string() << "\n";
  return 0;
}
