#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include "cgpip/transport/dds_job_source.hpp"
#include "dds_cluster_fixture.hpp"

extern char** environ;

using namespace cgpip;
using namespace cgpip::test;
using namespace cgpip::transport;

namespace {

constexpr dds_domainid_t kDomain = 43;
constexpr const char* kChildIsland = "killed-0";

}  // namespace

// Not run on its own (hidden): the island process that the next test starts and kills.
TEST_CASE("island process to be killed", "[.island-child]") {
  DdsDomain dds(kDomain);
  DdsJobSource source(dds.participant(kDomain));
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < end) {
    source.report({kChildIsland, 0, 0, 1.0});
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

TEST_CASE("the server notices an island process killed with SIGKILL within about a second") {
  DdsDomain dds(kDomain);
  // The silence fallback is far off, so only liveliness can find the dead process in time.
  ClusterServer server(dds.participant(kDomain), 30.0);

  const std::string self = "/proc/self/exe";
  char* argv[] = {const_cast<char*>(self.c_str()), const_cast<char*>("[.island-child]"), const_cast<char*>("-o"),
                  const_cast<char*>("/dev/null"), nullptr};
  pid_t child = 0;
  REQUIRE(posix_spawn(&child, self.c_str(), nullptr, nullptr, argv, environ) == 0);
  const bool joined = eventually([&] { return server.cluster.assignments().count(kChildIsland) > 0; });
  if (!joined) kill(child, SIGKILL);
  REQUIRE(joined);

  const auto killed = std::chrono::steady_clock::now();
  REQUIRE(kill(child, SIGKILL) == 0);
  int status = 0;
  waitpid(child, &status, 0);
  const bool noticed = eventually([&] { return server.cluster.assignments().count(kChildIsland) == 0; });
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - killed).count();
  std::cout << "island process killed with SIGKILL: noticed after " << ms << " ms\n";
  CHECK(noticed);
  CHECK(ms < 2500);
  // Counted as the server publishes the island's end, just after the cluster forgot it.
  CHECK(eventually([&] { return server.server.counters().islands_lost == 1; }, std::chrono::seconds(1)));
}
