// The bridge's input ports, as a YARP module's: registered by name, connected by the camera at the bridge's
// request (as `yarp connect` connects), listed under that name by the camera, and made again when the camera
// restarts. (Cutting one by name with `yarp disconnect`, and its staying cut, is in the end-to-end test.)
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#include "cgpip/fake_robot/simulator.hpp"
#include "cgpip/robot_bridge/bridge.hpp"
#include "cgpip/yarp/name_client.hpp"
#include "cgpip/yarp/name_server.hpp"
#include "cgpip/yarp/port.hpp"
#include "support/sanitizer_slowdown.hpp"
#include "support/wait.hpp"

using namespace cgpip;
using cgpip::yarp::Bottle;

TEST_CASE("bridge inputs: named ports that the cameras list, made again when a camera restarts", "[bridge][inputs]") {
  cgpip::yarp::NameServer server;  // outlives both simulators, as a yarpserver outlives a camera
  fake_robot::SimOptions so;
  so.external_name_server = server.address();
  so.fps = 20;
  auto sim = std::make_unique<fake_robot::Simulator>(so);
  sim->start();

  robot_bridge::BridgeOptions o;
  o.yarp = server.address();
  o.calibration_value = so.calibration;  // a localiser, so that the bridge reads the joints too
  o.silence = test::slow(o.silence);
  std::vector<std::string> lines;
  std::mutex lines_mutex;
  o.log = [&](const std::string& l) {
    std::lock_guard lock(lines_mutex);
    lines.push_back(l);
  };
  const auto said = [&](const std::string& what) {
    std::lock_guard lock(lines_mutex);
    return std::count_if(lines.begin(), lines.end(),
                         [&](const std::string& l) { return l.find(what) != std::string::npos; });
  };
  robot_bridge::Bridge bridge(o);
  std::atomic<bool> stop{false};
  std::thread running([&] { bridge.run(&stop); });
  struct Join {
    std::atomic<bool>& stop;
    std::thread& t;
    ~Join() {
      stop = true;
      if (t.joinable()) t.join();
    }
  } join{stop, running};

  cgpip::yarp::NameClient names(server.address());
  for (const char* port : {"/cgpip/bridge/cam/left:i", "/cgpip/bridge/cam/right:i", "/cgpip/bridge/head/state:i",
                           "/cgpip/bridge/torso/state:i"})
    CHECK(names.query(port));
  CHECK(test::eventually([&] { return bridge.stats().frames > 10; }, test::slow(std::chrono::seconds(5))));
  CHECK(said("reading /icub/cam/left on /cgpip/bridge/cam/left:i") == 1);
  // The camera lists the connection under the bridge port's name, which is what `yarp disconnect` names.
  auto list_out = [&](const std::string& source) {
    auto admin = cgpip::yarp::OutputConnection::open(names, source, "admin", {cgpip::yarp::Carrier::tcp});
    return admin.admin(Bottle{cgpip::yarp::vocab("list"), cgpip::yarp::vocab("out")});
  };
  CHECK(list_out("/icub/cam/left") == Bottle{"/cgpip/bridge/cam/left:i"});
  CHECK(list_out("/icub/head/state:o") == Bottle{"/cgpip/bridge/head/state:i"});

  // The cameras close (their ports say goodbye and unregister) and come back.
  sim->stop();
  sim.reset();
  CHECK(test::eventually([&] { return said("/icub/cam/left closed its port") == 1; },
                         test::slow(std::chrono::seconds(5))));
  const auto frames = bridge.stats().frames;
  sim = std::make_unique<fake_robot::Simulator>(so);
  sim->start();
  CHECK(test::eventually(
      [&] { return said("reconnected to /icub/cam/left") == 1 && said("reconnected to /icub/cam/right") == 1; },
      test::slow(std::chrono::seconds(5))));
  CHECK(test::eventually([&] { return bridge.stats().frames > frames + 10; }, test::slow(std::chrono::seconds(5))));
  CHECK(bridge.stats().reconnects >= 4);  // both cameras and both joint streams
  stop = true;
  running.join();
  sim->stop();
}
