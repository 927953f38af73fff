// A vote trained on the cluster: `cgpip submit --vote 3` makes three jobs, a server and an island process train
// them over loopback DDS (domain 73, used by no other test), and `cgpip results` with the three ids writes the
// vote of their bests. Each member must be its own job's best, as `cgpip results` of that job alone reports it.

#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cluster_processes.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip::test::cluster;

TEST_CASE("cluster: submit --vote 3 trains three jobs, and results of their ids writes their vote", "[cluster]") {
  cgpip::test::TempDir tmp("cluster-vote");
  const fs::path dir = tmp.path(), scenes = dir / "scenes";
  const std::string domain = "73";
  REQUIRE(
      run_child(command({"demo-scenes", "--out", scenes.string(), "--train", "4", "--validation", "2"}, domain, false),
                dir)
          .status == 0);
  LogsOnFailure logs{{dir / "server.err", dir / "island.err"}};
  Process server(command({"server", "--db", (dir / "jobs.db").string()}, domain), dir / "server.out",
                 dir / "server.err");
  Process island(command({"island", "--threads", "2", "--cache-mb", "32"}, domain), dir / "island.out",
                 dir / "island.err");
  const auto submitted = run_child(command({"submit", scenes.string(), "--vote", "3", "--max-evals", "1500", "--resize",
                                            "96x72", "--graph-length", "30", "--seed", "4"},
                                           domain),
                                   dir, 60);
  INFO("submit: " << submitted.out << submitted.err);
  REQUIRE(submitted.status == 0);
  std::istringstream printed(submitted.out);
  std::vector<std::string> ids;
  for (std::string id; printed >> id;) ids.push_back(id);
  REQUIRE(ids.size() == 3);
  CHECK(submitted.err.find("the members of a vote of 3") != std::string::npos);
  // One wait for all three, which says how each ended.
  const auto waited = run_child(command({"wait", ids[0], ids[1], ids[2], "--timeout", "120"}, domain), dir, 150);
  INFO("wait: " << waited.out << waited.err);
  REQUIRE(waited.status == 0);
  CHECK(waited.out == ids[0] + " done\n" + ids[1] + " done\n" + ids[2] + " done\n");
  // The status table names each member whole: the names differ only at their ends.
  const auto table = run_child(command({"status"}, domain), dir, 60);
  REQUIRE(table.status == 0);
  for (int k = 1; k <= 3; ++k)
    CHECK(table.out.find("scenes (vote member " + std::to_string(k) + " of 3)") != std::string::npos);

  const auto voted = run_child(
      command({"results", ids[0], ids[1], ids[2], "--out", (dir / "vote").string(), "--no-export"}, domain), dir, 60);
  INFO("results: " << voted.out << voted.err);
  REQUIRE(voted.status == 0);
  const nlohmann::json vote = nlohmann::json::parse(cgpip::read_text_file(dir / "vote" / "best.json"));
  CHECK(vote["version"] == 3);
  CHECK(vote["vote"]["quorum"] == 2);
  REQUIRE(vote["vote"]["members"].size() == 3);
  const nlohmann::json summary = nlohmann::json::parse(cgpip::read_text_file(dir / "vote" / "summary.json"));
  REQUIRE(summary["vote"]["members"].size() == 3);
  std::uint64_t budgets = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    // Member k is job k's best, as the results of that job alone have it.
    const fs::path alone = dir / ("member" + std::to_string(k));
    const auto one = run_child(command({"results", ids[k], "--out", alone.string(), "--no-export"}, domain), dir, 60);
    INFO("results " << ids[k] << ": " << one.out << one.err);
    REQUIRE(one.status == 0);
    const nlohmann::json member = nlohmann::json::parse(cgpip::read_text_file(alone / "best.json"));
    CHECK(member["nodes"] == vote["vote"]["members"][k]["nodes"]);
    const nlohmann::json settings = nlohmann::json::parse(cgpip::read_text_file(alone / "summary.json"))["settings"];
    CHECK(settings["seed"] == summary["vote"]["members"][k]["seed"]);
    budgets += settings["max_evaluations"].get<std::uint64_t>();
  }
  CHECK(budgets == 1500);
  CHECK(vote["vote"]["members"][0]["nodes"] != vote["vote"]["members"][1]["nodes"]);

  // A wait for several ends with 3 when one of them was cancelled, after saying how each ended.
  const auto long_job =
      run_child(command({"submit", scenes.string(), "--max-evals", "100000000", "--resize", "96x72"}, domain), dir, 60);
  REQUIRE(long_job.status == 0);
  const std::string cancelled = std::to_string(std::stoll(long_job.out));
  REQUIRE(run_child(command({"cancel", cancelled}, domain), dir, 60).status == 0);
  const auto mixed = run_child(command({"wait", ids[0], cancelled}, domain), dir, 60);
  CHECK(mixed.status == 3);
  CHECK(mixed.out == ids[0] + " done\n" + cancelled + " cancelled\n");

  const auto refused =
      run_child(command({"results", ids[0], "--quorum", "2", "--out", (dir / "x").string()}, domain), dir, 60);
  CHECK(refused.status != 0);
  CHECK(refused.err.find("--quorum: a vote takes two or more jobs") != std::string::npos);
}
