// The dashboard in-process, over real HTTP (cpp-httplib's client against its server), on a real cluster and
// SQLite file: the API's shapes, the Prometheus text (a job name with quotes and a newline stays one label),
// the token rule, and the listen address.

#include <regex>
#include <stdexcept>
#include <string>

#include <httplib.h>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cgpip/dashboard/dashboard.hpp"
#include "cgpip/server/cluster.hpp"
#include "support/demo_samples.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip;

TEST_CASE("dashboard: the API, /metrics and cancel over real HTTP") {
  test::TempDir dir("dashboard");
  JobStore store(dir.path() / "jobs.db");
  Cluster cluster(store);
  const std::string name = "cup \"A\"\nline two \\ <b>";
  JobSettings settings;
  settings.stop.max_evaluations = 1000000;  // runs through the test: no island evaluates here
  const std::int64_t job = cluster.submit(name, settings, test::demo_dataset());
  cluster.report({"host1-42-0", job, 1000, 0.5, 0.75});

  dashboard::DashboardOptions options;
  options.port = 0;
  options.token = "t0ken";
  options.cache_dir = dir.path() / "cache";
  dashboard::Dashboard web(cluster, options);
  REQUIRE(web.port() > 0);
  httplib::Client http("127.0.0.1", web.port());

  SECTION("/api/status mirrors the status of every job, with a version") {
    const auto r = http.Get("/api/status");
    REQUIRE(r);
    CHECK(r->status == 200);
    const auto body = nlohmann::json::parse(r->body);
    CHECK(body.at("version") == 1);
    REQUIRE(body.at("jobs").size() == 1);
    CHECK(body["jobs"][0].at("id") == job);
    CHECK(body["jobs"][0].at("name") == name);
    CHECK(body["jobs"][0].at("state") == "running");
    CHECK(body["jobs"][0].contains("evaluations_per_second"));
  }
  SECTION("/api/islands names the host and process of a default island id") {
    const auto r = http.Get("/api/islands");
    REQUIRE(r);
    const auto body = nlohmann::json::parse(r->body);
    REQUIRE(body.at("islands").size() == 1);
    CHECK(body["islands"][0].at("host") == "host1");
    CHECK(body["islands"][0].at("process") == "42");
    CHECK(body["islands"][0].at("job") == job);
    CHECK(body["islands"][0].at("speed") == 0.75);
  }
  SECTION("/metrics is the Prometheus text format, with the job's name escaped in its label") {
    const auto r = http.Get("/metrics");
    REQUIRE(r);
    CHECK(r->get_header_value("Content-Type").rfind("text/plain; version=0.0.4", 0) == 0);
    const std::string& text = r->body;
    CHECK(text.find("cgpip_jobs{state=\"running\"} 1\n") != std::string::npos);
    CHECK(text.find("cgpip_live_islands 1\n") != std::string::npos);
    CHECK(text.find("cgpip_job_evaluations_total{job=\"" + std::to_string(job) +
                    "\",name=\"cup \\\"A\\\"\\nline two \\\\ <b>\"} ") != std::string::npos);
    // Every line is a comment or NAME{LABELS} VALUE.
    const std::regex line(R"((# (HELP|TYPE) .*)|([a-z_]+(\{[^\n]*\})? [-+0-9.eEInfNa]+))");
    std::size_t start = 0;
    for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
      const std::string l = text.substr(start, end - start);
      INFO(l);
      CHECK(std::regex_match(l, line));
    }
  }
  SECTION("cancel needs the token") {
    CHECK(http.Post("/api/jobs/" + std::to_string(job) + "/cancel", "", "text/plain")->status == 403);
    httplib::Headers wrong = {{"Authorization", "Bearer t0kem"}};
    CHECK(http.Post("/api/jobs/" + std::to_string(job) + "/cancel", wrong, "", "text/plain")->status == 403);
    CHECK(cluster.is_running(job));
    httplib::Headers right = {{"Authorization", "Bearer t0ken"}};
    CHECK(http.Post("/api/jobs/" + std::to_string(job) + "/cancel", right, "", "text/plain")->status == 200);
    CHECK_FALSE(cluster.is_running(job));
  }
  SECTION("unknown jobs and files are 404, and a path cannot leave the job's folder") {
    CHECK(http.Get("/api/jobs/999")->status == 404);
    CHECK(http.Get("/api/jobs/" + std::to_string(job) + "/files/..%2Fjobs.db")->status == 404);
    CHECK(http.Get("/api/jobs/" + std::to_string(job) + "/overlays/..%2F..%2Fjobs.db")->status == 404);
  }
  SECTION("a second dashboard on the same port is refused, naming the address") {
    dashboard::DashboardOptions same = options;
    same.port = web.port();
    CHECK_THROWS_WITH(dashboard::Dashboard(cluster, same), Catch::Contains("127.0.0.1:" + std::to_string(web.port())));
  }
}

TEST_CASE("dashboard: listen addresses") {
  std::string host = "127.0.0.1";
  int port = 0;
  dashboard::parse_listen_address("0.0.0.0:9000", host, port);
  CHECK(host == "0.0.0.0");
  CHECK(port == 9000);
  dashboard::parse_listen_address(":8081", host, port);
  CHECK(port == 8081);
  dashboard::parse_listen_address("8082", host, port);
  CHECK(port == 8082);
  CHECK_THROWS_AS(dashboard::parse_listen_address("localhost:http", host, port), std::invalid_argument);
  CHECK_THROWS_AS(dashboard::parse_listen_address("127.0.0.1:70000", host, port), std::invalid_argument);
  CHECK_THROWS_AS(dashboard::parse_listen_address("", host, port), std::invalid_argument);
}
