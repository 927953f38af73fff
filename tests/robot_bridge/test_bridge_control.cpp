// The bridge's control port deploys code (`add NAME DIR` compiles and loads a filter), so the folders it
// may take it from are the operator's choice, not a network peer's.
#include <catch2/catch.hpp>

#include <filesystem>

#include "cgpip/robot_bridge/bridge.hpp"
#include "cgpip/yarp/name_server.hpp"
#include "support/temp_dir.hpp"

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
