// `cgpip train --vote N` in its library: N searches that exchange nothing, each with its share of the budget, and a
// report of their vote. Each member is checked against a run of its own, and the vote's scores against masks
// counted here pixel by pixel.

#include <catch2/catch.hpp>

#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "cgpip/datasets/demo_scenes.hpp"
#include "cgpip/functions/ops.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/island/fitness.hpp"
#include "cgpip/server/cluster.hpp"
#include "cgpip/training/run_training.hpp"
#include "cgpip/training/training_report.hpp"
#include "cgpip/training/vote_jobs.hpp"
#include "cgpip/training/write_report.hpp"
#include "support/files.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip;
using namespace cgpip::test;
namespace fs = std::filesystem;

namespace {

Dataset vote_scenes(const fs::path& dir) {
  DemoSceneOptions scenes;
  scenes.train = 3;
  scenes.validation = 2;
  scenes.size = {96, 72};
  write_demo_scenes(dir, scenes);
  return load_dataset(dir);
}

TrainSettings one_island(std::uint64_t evaluations, std::uint64_t seed, int vote) {
  TrainSettings s;
  s.islands = 1;
  s.stop.max_evaluations = evaluations;
  s.seed = seed;
  s.progress = false;
  s.vote = vote;
  return s;
}

nlohmann::json read_vote_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

const std::atomic<bool> kNoStop{false};

// The vote at `quorum` of the members' own masks, counted pixel by pixel.
cv::Mat voted_mask(const Vote& vote, const Sample& s) {
  std::vector<cv::Mat> masks;
  for (const Detector& m : vote.members) masks.push_back(detector_result(m, run_program(decode(m.genome), s.planes)));
  cv::Mat voted(s.target.size(), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < voted.rows; ++y)
    for (int x = 0; x < voted.cols; ++x) {
      int marks = 0;
      for (const cv::Mat& m : masks) marks += m.at<unsigned char>(y, x) != 0;
      voted.at<unsigned char>(y, x) = marks >= vote.quorum ? 255 : 0;
    }
  return voted;
}

}  // namespace

TEST_CASE("each member of a vote is the run its own seed and share of the budget give alone") {
  TempDir dir("vote_members");
  const Dataset d = vote_scenes(dir.path() / "scenes");
  const TrainResult vote = run_training(d, one_island(1500, 7, 3), kNoStop);
  REQUIRE(vote.vote.size() == 3);
  CHECK(vote.quorum == 2);
  std::uint64_t left = 1500, seeds_differ = 0, programs_run = 0;
  for (int k = 0; k < 3; ++k) {
    const std::uint64_t share = vote_member_budget(left, 3 - k, 0);
    CHECK(share == 500);  // no member stops early: each has a third, whatever the ones before it overshot
    const TrainResult alone = run_training(d, one_island(share, vote_member_seed(7, k), 1), kNoStop);
    INFO("member " << k << ", budget " << share);
    CHECK(alone.vote.empty());
    CHECK(alone.best.best == vote.vote[static_cast<std::size_t>(k)].best.best);
    CHECK(alone.best.evaluations == vote.vote[static_cast<std::size_t>(k)].best.evaluations);
    // What a member overshot its share by is not taken from the members after it.
    CHECK(alone.best.evaluations >= share);
    left -= std::min(left, std::min(alone.best.evaluations, share));
    programs_run += alone.islands.stats.evaluations;
    seeds_differ += vote_member_seed(7, k) != vote_member_seed(8, k);
  }
  // The run's island counters are all the members' work, not the first's.
  CHECK(vote.islands.stats.evaluations == programs_run);
  CHECK(vote_member_seed(7, 0) == 7);
  CHECK(seeds_differ == 3);
  // The members searched apart: no two found the same genome.
  CHECK(vote.vote[0].best.best != vote.vote[1].best.best);
  CHECK(vote.vote[1].best.best != vote.vote[2].best.best);
}

TEST_CASE("a vote's report scores its masks, which the members' own masks give by count, and exports the vote") {
  TempDir dir("vote_report");
  const Dataset d = vote_scenes(dir.path() / "scenes");
  const TrainSettings settings = one_island(1200, 3, 3);
  write_report(dir.path() / "run", training_report(d, settings, run_training(d, settings, kNoStop)),
               {.export_code = true, .progress = false});
  const fs::path run = dir.path() / "run";

  const VoteFile best = load_vote(run / "best.json");
  REQUIRE(best.version == kVoteFormatVersion);
  REQUIRE(best.vote.members.size() == 3);
  REQUIRE(best.vote.quorum == 2);
  // The vote's validation counts, pixel by pixel: a pixel is the object where at least two members' masks mark it.
  Confusion pooled;
  for (const Sample& v : d.validation) {
    const cv::Mat voted = voted_mask(best.vote, v);
    pooled += confusion_of_masks(voted, v.target);
    CHECK(cv::countNonZero(voted != cv::imread((run / "masks" / (v.name + ".png")).string(), cv::IMREAD_GRAYSCALE)) ==
          0);
  }
  const nlohmann::json summary = read_vote_json(run / "summary.json");
  CHECK(summary["validation"]["tp"] == pooled.tp);
  CHECK(summary["validation"]["fp"] == pooled.fp);
  CHECK(summary["validation"]["mcc"].get<double>() == Approx(pooled.mcc()));
  CHECK(summary["vote"]["quorum"] == 2);
  REQUIRE(summary["vote"]["members"].size() == 3);
  std::uint64_t evaluations = 0;
  for (const auto& m : summary["vote"]["members"]) evaluations += m["evaluations"].get<std::uint64_t>();
  CHECK(summary["evaluations"] == evaluations);
  CHECK(summary["endpoint"].is_null());
  CHECK(summary["settings"]["vote"] == 3);

  // history.csv: every member's syncs, each row saying whose.
  std::istringstream csv(read_file(run / "history.csv"));
  std::string line;
  std::getline(csv, line);
  CHECK(line.substr(line.rfind(',')) == ",member");
  std::set<std::string> members;
  while (std::getline(csv, line)) members.insert(line.substr(line.rfind(',') + 1));
  CHECK(members == std::set<std::string>{"1", "2", "3"});

  // The export is of the vote: its pruned.json a vote of the same size, its manifest saying so.
  const VoteFile pruned = load_vote(run / "export" / "pruned.json");
  CHECK(pruned.vote.members.size() == 3);
  const nlohmann::json manifest = read_vote_json(run / "export" / "export.json");
  CHECK(manifest["vote"]["members"] == 3);
  CHECK(manifest["vote"]["quorum"] == 2);
  CHECK(manifest["endpoint"].is_null());
  const std::string report = read_file(run / "export" / "report.html");
  CHECK(report.find("A vote of 3 detectors") != std::string::npos);
  CHECK(report.find("Graph of member 3") != std::string::npos);
  CHECK(summary["export"]["vote"]["members"] == 3);
}

TEST_CASE("the same seed gives the same vote, byte for byte, on one island") {
  TempDir dir("vote_repeat");
  const Dataset d = vote_scenes(dir.path() / "scenes");
  const TrainSettings settings = one_island(900, 11, 2);
  for (const char* name : {"a", "b"})
    write_report(dir.path() / name, training_report(d, settings, run_training(d, settings, kNoStop)),
                 {.export_code = false, .progress = false});
  CHECK(read_file(dir.path() / "a" / "best.json") == read_file(dir.path() / "b" / "best.json"));
  CHECK_FALSE(read_file(dir.path() / "a" / "best.json").empty());
}

TEST_CASE("a vote is refused where it cannot run, naming why") {
  TempDir dir("vote_refused");
  const Dataset d = vote_scenes(dir.path() / "scenes");
  TrainSettings s = one_island(100, 1, 3);
  s.fitness = FitnessType::mae;
  CHECK_THROWS_WITH(run_training(d, s, kNoStop), Catch::Contains("a filter (mae) makes no mask to vote with"));
  s = one_island(100, 1, 3);
  s.search.time_objective = true;
  CHECK_THROWS_WITH(run_training(d, s, kNoStop), Catch::Contains("no quality-against-time front"));
  s = one_island(100, 1, 3);
  s.quorum = 4;
  CHECK_THROWS_WITH(run_training(d, s, kNoStop), Catch::Contains("quorum 4 of a vote of 3"));
  s = one_island(100, 1, 17);
  CHECK_THROWS_WITH(run_training(d, s, kNoStop), Catch::Contains("a vote of 17 detectors (1..16)"));
}

// The vote on a cluster: `cgpip submit --vote N` makes N jobs with vote_member_job, and `cgpip results` writes the
// vote of their bests with vote_job_report. The jobs run here one after the other on one island of a real cluster
// with its database file, so each member is checked against a run of its own seed and share alone.
TEST_CASE("a vote of cluster jobs: each member is its job's best, and the report votes them as train does") {
  TempDir dir("vote_jobs");
  const Dataset d = vote_scenes(dir.path() / "scenes");
  JobSettings base;
  base.seed = 5;
  base.stop.max_evaluations = 1000;
  JobStore store(dir.path() / "jobs.db");
  Cluster cluster(store);
  std::vector<std::int64_t> ids;
  std::uint64_t shares = 0;
  for (int k = 0; k < 3; ++k) {
    const JobSettings member = vote_member_job(base, 3, k);
    CHECK(member.seed == vote_member_seed(5, k));
    shares += member.stop.max_evaluations;
    ids.push_back(cluster.submit(vote_member_name("scenes", 3, k), member, d));
    IslandPoolSettings pool;
    pool.islands = 1;
    std::atomic<bool> stop{false};
    std::thread islands([&] { run_island_pool(cluster, pool, stop); });
    while (cluster.is_running(ids.back())) {
      cluster.tick();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    stop = true;
    islands.join();
  }
  CHECK(shares == 1000);
  CHECK(store.job(ids[1])->name == "scenes (vote member 2 of 3)");

  std::vector<JobResult> jobs;
  for (const std::int64_t id : ids) jobs.push_back(load_job_result(store, id));
  const fs::path run = dir.path() / "run";
  write_report(run, vote_job_report(jobs, 0, run / "dataset"), {.export_code = false, .progress = false});
  const VoteFile best = load_vote(run / "best.json");
  REQUIRE(best.vote.members.size() == 3);
  CHECK(best.vote.quorum == 2);
  const nlohmann::json summary = read_vote_json(run / "summary.json");
  for (int k = 0; k < 3; ++k) {
    const auto u = static_cast<std::size_t>(k);
    INFO("member " << k);
    // The job's stored best, and the one a run of its seed and share alone finds.
    CHECK(best.vote.members[u].genome == store.best(ids[u])->genome);
    TrainSettings alone = one_island(vote_member_job(base, 3, k).stop.max_evaluations, vote_member_seed(5, k), 1);
    CHECK(run_training(d, alone, kNoStop).best.best == best.vote.members[u].genome);
    CHECK(summary["vote"]["members"][u]["seed"] == vote_member_seed(5, k));
  }
  CHECK(best.vote.members[0].genome != best.vote.members[1].genome);
  CHECK(summary["settings"]["max_evaluations"] == 1000);
  CHECK(summary["settings"]["vote"] == 3);
  // A cluster's member jobs run at once: the vote took its longest member's time, and did all their work.
  double longest = 0;
  std::uint64_t work = 0;
  for (const auto& m : summary["vote"]["members"])
    longest = std::max(longest, m["seconds"].get<double>()), work += m["evaluations"].get<std::uint64_t>();
  CHECK(summary["seconds"].get<double>() == Approx(longest));
  CHECK(summary["evaluations"].get<std::uint64_t>() == work);
  // The report's masks are the members' vote, counted here.
  for (const Sample& v : d.validation)
    CHECK(cv::countNonZero(voted_mask(best.vote, v) !=
                           cv::imread((run / "masks" / (v.name + ".png")).string(), cv::IMREAD_GRAYSCALE)) == 0);

  // Refused, naming the cause.
  CHECK_THROWS_WITH(vote_job_report({jobs[0]}, 0, dir.path() / "x"), Catch::Contains("a vote of 1 jobs"));
  CHECK_THROWS_WITH(vote_job_report(jobs, 4, dir.path() / "x"), Catch::Contains("quorum 4 of a vote of 3 jobs"));
  CHECK_THROWS_WITH(vote_job_report({jobs[0], jobs[1], jobs[0]}, 0, dir.path() / "x"),
                    Catch::Contains("job " + std::to_string(ids[0]) + " is given twice"));
  std::vector<JobResult> other = jobs;
  other[2].dataset.validation.pop_back();
  CHECK_THROWS_WITH(vote_job_report(other, 0, dir.path() / "x"),
                    Catch::Contains("job " + std::to_string(ids[2]) + "'s images differ from job " +
                                    std::to_string(ids[0]) + "'s: 1 validation images against 2"));
  other = jobs;
  // A copy of its own: the results' images share their pixels with `jobs`.
  other[1].dataset.train[1].frame = other[1].dataset.train[1].frame.clone();
  other[1].dataset.train[1].frame.at<cv::Vec3b>(3, 4)[0] ^= 1;
  CHECK_THROWS_WITH(vote_job_report(other, 0, dir.path() / "x"),
                    Catch::Contains("training image 2 (" + d.train[1].name + ")"));
  other = jobs;
  other[1].best.reset();
  CHECK_THROWS_WITH(vote_job_report(other, 0, dir.path() / "x"), Catch::Contains("has no best individual"));
  // A member without an evaluation budget leaves the vote without one.
  other = jobs;
  other[1].settings.stop.max_evaluations = 0;
  CHECK(vote_job_report(other, 0, dir.path() / "y").settings.stop.max_evaluations == 0);
  other = jobs;
  other[0].settings.fitness = FitnessType::mae;
  CHECK_THROWS_WITH(vote_job_report(other, 0, dir.path() / "x"), Catch::Contains("a filter (mae)"));
}

TEST_CASE("a vote's totals add up its groups of members: work always, time each group's longest") {
  const auto member = [](std::uint64_t evaluations, std::uint64_t at_best, double seconds, double seconds_at_best) {
    JobSnapshot s;
    s.evaluations = evaluations, s.evaluations_at_best = at_best;
    s.seconds = seconds, s.seconds_at_best = seconds_at_best;
    s.syncs = 1;
    return s;
  };
  const JobSnapshot a = member(100, 80, 10, 8), b = member(200, 50, 30, 5), c = member(300, 290, 20, 19),
                    e = member(400, 10, 5, 1);
  const std::vector<const JobSnapshot*> all = {&a, &b, &c, &e};
  // One after the other: everything adds up, and the last improvement is the last member's, after the others.
  const JobSnapshot in_turn = vote_totals(all, 1);
  CHECK(in_turn.evaluations == 1000);
  CHECK(in_turn.syncs == 4);
  CHECK(in_turn.seconds == Approx(65));
  CHECK(in_turn.evaluations_at_best == 600 + 10);
  CHECK(in_turn.seconds_at_best == Approx(60 + 1));
  CHECK(vote_totals(all).seconds == in_turn.seconds);
  // All at once: the work adds up, the time is the longest member's, the last improvement the latest.
  const JobSnapshot together = vote_totals(all, 4);
  CHECK(together.evaluations == 1000);
  CHECK(together.seconds == Approx(30));
  CHECK(together.seconds_at_best == Approx(19));
  CHECK(together.evaluations_at_best == 80 + 50 + 290 + 10);
  // Two at a time: (a, b) for 30 s, then (c, e) for 20 s.
  const JobSnapshot pairs = vote_totals(all, 2);
  CHECK(pairs.seconds == Approx(50));
  CHECK(pairs.seconds_at_best == Approx(30 + 19));
  CHECK(pairs.evaluations_at_best == 300 + 290 + 10);
}

TEST_CASE("a vote's member jobs share the budget: all of it, at least one evaluation each, none for no budget") {
  for (int members = 1; members <= kMaxVoters; ++members)
    for (std::uint64_t total = 0; total <= 40; ++total) {
      JobSettings base;
      base.seed = 9;
      base.stop.max_evaluations = total;
      base.stop.time_limit_seconds = 30;
      std::uint64_t sum = 0;
      for (int k = 0; k < members; ++k) {
        const JobSettings m = vote_member_job(base, members, k);
        INFO(members << " members, budget " << total << ", member " << k);
        CHECK(m.seed == vote_member_seed(9, k));
        CHECK(m.stop.time_limit_seconds == 30);
        // 0 is no budget, and stays none; a budget never leaves a member with none.
        CHECK((m.stop.max_evaluations == 0) == (total == 0));
        sum += m.stop.max_evaluations;
      }
      INFO(members << " members, budget " << total);
      if (total >= static_cast<std::uint64_t>(members)) CHECK(sum == total);
      if (total > 0 && total < static_cast<std::uint64_t>(members)) CHECK(sum == static_cast<std::uint64_t>(members));
    }
  CHECK(vote_member_name("cups", 4, 1) == "cups (vote member 2 of 4)");
}
