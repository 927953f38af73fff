// The bridge's control port deploys code (`add NAME DIR` compiles and loads a filter), so the folders it
// may take it from are the operator's choice, not a network peer's.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "cgpip/robot_bridge/bridge.hpp"
#include "cgpip/yarp/name_client.hpp"
#include "cgpip/yarp/name_server.hpp"
#include "cgpip/yarp/port.hpp"
#include "support/temp_dir.hpp"
#include "support/wait.hpp"

using namespace cgpip;
using cgpip::yarp::Bottle;
namespace fs = std::filesystem;

namespace {

std::string said(robot_bridge::Bridge& bridge, const fs::path& dir) {
  return bridge.control(Bottle{"add", "cup", dir.string()}).to_text();
}

}  // namespace

TEST_CASE("the control port's add deploys only from the folders the operator allowed", "[bridge][control]") {
  cgpip::yarp::NameServer names;
  const test::TempDir tmp("bridge_dirs");
  const fs::path allowed = tmp.path() / "exports", outside = tmp.path() / "elsewhere";
  fs::create_directories(allowed / "cup");
  fs::create_directories(outside / "evil");
  fs::create_directory_symlink(outside / "evil", allowed / "link");
  robot_bridge::BridgeOptions o;
  o.yarp = names.address();
  o.seconds = 0.1;

  SECTION("without --allow-dir, add is off") {
    robot_bridge::Bridge bridge(o);
    CHECK_THAT(said(bridge, allowed / "cup"), Catch::Contains("add is off") && Catch::Contains("--allow-dir"));
  }
  SECTION("with it, only what is inside, once .. and links are resolved") {
    o.allowed_dirs = {allowed};
    robot_bridge::Bridge bridge(o);
    for (const fs::path& escape :
         {outside / "evil", allowed / ".." / "elsewhere" / "evil", allowed / "link", fs::path("/etc")}) {
      INFO(escape);
      CHECK_THAT(said(bridge, escape), Catch::Contains("not inside a folder the bridge allows"));
    }
    CHECK_THAT(said(bridge, allowed / "nothing"), Catch::Contains("no folder"));
    // Inside: it goes on to the deployment, which refuses this empty folder for want of an export.
    const std::string inside = said(bridge, allowed / "cup");
    CHECK_THAT(inside, Catch::StartsWith("error") && Catch::Contains("no exported filter"));
    CHECK(bridge.filter_names().empty());
  }
}

// `yarp write /cgpip/bridge/rpc` sends its lines as data that expects no reply ('D'); YARP's RPC ports run them
// all the same. Over each carrier that `yarp write` may use, a `def` sent that way must take effect.
TEST_CASE("the control port runs commands that expect no reply, as yarp write sends them", "[bridge][control]") {
  cgpip::yarp::NameServer server;
  robot_bridge::BridgeOptions o;
  o.yarp = server.address();
  o.seconds = 0.1;
  std::vector<std::string> lines;
  std::mutex lines_mutex;
  o.log = [&](const std::string& l) {
    std::lock_guard lock(lines_mutex);
    lines.push_back(l);
  };
  robot_bridge::Bridge bridge(o);
  cgpip::yarp::NameClient names(server.address());
  const auto said = [&](const std::string& what) {
    std::lock_guard lock(lines_mutex);
    return std::count_if(lines.begin(), lines.end(),
                         [&](const std::string& l) { return l.find(what) != std::string::npos; });
  };
  int k = 0;
  for (const auto carrier : {cgpip::yarp::Carrier::tcp, cgpip::yarp::Carrier::text}) {
    INFO(cgpip::yarp::carrier_name(carrier));
    auto out = cgpip::yarp::OutputConnection::open(names, "/cgpip/bridge/rpc", "/yarp/write", {carrier});
    const std::string object = std::string("ball").append(std::to_string(k++));
    out.write(Bottle{"def", object, "tgt"});
    CHECK(test::eventually([&] { return said("control: def " + object + " tgt") == 1; }, std::chrono::seconds(5)));
    CHECK(test::eventually([&] { return said("(no reply expected)") == k; }, std::chrono::seconds(5)));
  }
  // An answered request ('d', as `yarp rpc` sends) runs once, not once more from the queue.
  auto rpc = cgpip::yarp::OutputConnection::open(names, "/cgpip/bridge/rpc", "/yarp/rpc", {});
  rpc.rpc(Bottle{"list"});  // no filters: an empty list
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  CHECK(said("control: list") == 1);
}
