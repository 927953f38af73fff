// The world model and the grasp reflex against recording fakes: which requests go to MoBeE and the grasper, and
// when.
#include <algorithm>

#include <catch2/catch.hpp>

#include "bridge_fixture.hpp"
#include "cgpip/robot_bridge/grasp.hpp"
#include "cgpip/robot_bridge/world_model.hpp"

using namespace cgpip;
using Eigen::Vector3d;
using robot_bridge::WorldModel;

TEST_CASE("bridge world model: mk once, set rate-limited and only on motion, rm after the timeout", "[bridge][world]") {
  test::RecordingRpc mobee;
  robot_bridge::WorldModelOptions o;  // 0.2 s, 5 mm, 2 s
  WorldModel world(mobee.rpc(), o);
  world.observe("ball", Vector3d(0.4, 0.1, 0.03), 0.0);
  REQUIRE(mobee.requests.size() == 1);
  CHECK(mobee.requests[0] == "mk sph 0.03 0.4 0.1 0.03");
  REQUIRE(world.object("ball"));
  CHECK(world.object("ball")->name == "sph1");

  // 10 Hz of observations moving 1 cm/s: 1 mm per frame, so a set every 5 mm, and never faster than 5 Hz.
  for (int i = 1; i <= 20; ++i) world.observe("ball", Vector3d(0.4 + 0.001 * i, 0.1, 0.03), 0.1 * i);
  const auto sets = mobee.starting("set");
  CHECK(mobee.starting("mk").size() == 1);
  REQUIRE(sets.size() >= 3);
  CHECK(sets.size() <= 4);  // 20 mm in 2 s: at most one per 5+ mm
  CHECK(sets[0].rfind("set sph1 ", 0) == 0);

  // Standing still: nothing more, however often it is seen.
  const std::size_t before = mobee.requests.size();
  for (int i = 0; i < 10; ++i) world.observe("ball", Vector3d(0.42, 0.1, 0.03), 2.1 + 0.1 * i);
  world.observe("ball", Vector3d(0.4215, 0.1, 0.03), 3.2);  // 1.5 mm from the last sent: not worth a set
  CHECK(mobee.requests.size() - before <= 1);               // at most the set for the last 1 mm steps

  // A jump is sent, but not before 0.2 s after the previous set.
  mobee.requests.clear();
  world.observe("ball", Vector3d(0.5, 0.1, 0.03), 3.25);
  world.observe("ball", Vector3d(0.5, 0.1, 0.03), 3.30);
  CHECK(mobee.requests.size() <= 1);
  world.update(3.6);
  REQUIRE(mobee.starting("set").size() == 1);
  CHECK(mobee.starting("set").back() == "set sph1 0.5 0.1 0.03");

  // Unseen: rm after 2 s, then a new mk at the next sight.
  mobee.requests.clear();
  world.update(4.0);
  CHECK(mobee.requests.empty());
  world.update(5.31);
  REQUIRE(mobee.requests.size() == 1);
  CHECK(mobee.requests[0] == "rm sph1");
  CHECK(world.object("ball")->name.empty());
  world.update(9.0);
  CHECK(mobee.requests.size() == 1);
  world.observe("ball", Vector3d(0.3, 0, 0.03), 9.1);
  CHECK(mobee.requests.back() == "mk sph 0.03 0.3 0.0 0.03");
  CHECK(world.object("ball")->name == "sph2");
}

TEST_CASE("bridge world model: time without frames does not count as unseen", "[bridge][world]") {
  test::RecordingRpc mobee;
  WorldModel world(mobee.rpc());  // forget after 2 s
  world.observe("ball", Vector3d(0.4, 0.1, 0.03), 0.0);
  world.update(0.5);
  // Five seconds without a stereo pair (pairing failing, a camera away): the bridge did not look.
  for (double t = 0.6; t <= 5.5; t += 0.1) world.update(t, false);
  CHECK(mobee.starting("rm").empty());
  REQUIRE(world.object("ball"));
  CHECK(world.object("ball")->name == "sph1");
  // Looking again without seeing it: forgotten 2 s of looking after it was last seen (0.5 s before the blind spell).
  world.update(6.0);
  CHECK(mobee.starting("rm").empty());
  world.update(7.1);
  REQUIRE(mobee.starting("rm").size() == 1);
  CHECK(mobee.starting("rm")[0] == "rm sph1");
}

TEST_CASE("bridge world model: def as configured and as commanded", "[bridge][world]") {
  test::RecordingRpc mobee;
  WorldModel world(mobee.rpc());
  world.define("cup", true);  // before first sight: remembered
  CHECK(mobee.requests.empty());
  world.observe("cup", Vector3d(0.4, 0, 0.1), 0);
  world.observe("box", Vector3d(0.3, 0.2, 0.1), 0);
  REQUIRE(mobee.requests.size() == 3);
  CHECK(mobee.requests[0] == "mk sph 0.03 0.4 0.0 0.1");
  CHECK(mobee.requests[1] == "def sph1 tgt");
  CHECK(mobee.requests[2] == "mk sph 0.03 0.3 0.2 0.1");  // new objects are obstacles already: no def
  REQUIRE(world.target());
  CHECK(world.target()->filter == "cup");
  world.define("cup", false);
  world.define("box", true);
  CHECK(mobee.requests[3] == "def sph1 obs");
  CHECK(mobee.requests[4] == "def sph2 tgt");
  CHECK(world.target()->filter == "box");
  world.forget("box");
  CHECK(mobee.requests.back() == "rm sph2");
  CHECK_FALSE(world.object("box"));
  CHECK_FALSE(world.target());
  world.clear();
  CHECK(mobee.requests.back() == "rm sph1");
}

TEST_CASE("bridge world model: a failing MoBeE is retried, not flooded", "[bridge][world]") {
  test::RecordingRpc mobee;
  mobee.fail = true;
  std::vector<std::string> lines;
  WorldModel world(mobee.rpc(), {}, [&](const std::string& l) { lines.push_back(l); });
  for (int i = 0; i < 10; ++i) world.observe("ball", Vector3d(0.4, 0, 0.03), 0.01 * i);
  CHECK(mobee.requests.size() == 1);  // one mk in the first 0.1 s
  CHECK(world.object("ball")->name.empty());
  mobee.fail = false;
  world.observe("ball", Vector3d(0.4, 0, 0.03), 0.25);
  CHECK(world.object("ball")->name == "sph1");
  CHECK(std::any_of(lines.begin(), lines.end(),
                    [](const std::string& l) { return l.find("failed") != std::string::npos; }));
}

TEST_CASE("bridge world model: while MoBeE is away mk backs off to every 5 s, and the log says so once",
          "[bridge][world]") {
  test::RecordingRpc mobee;
  mobee.fail = true;
  std::vector<std::string> lines;
  WorldModel world(mobee.rpc(), {}, [&](const std::string& l) { lines.push_back(l); });
  // 30 s of sightings at 10 Hz: 300 chances to send mk.
  for (int i = 0; i < 300; ++i) {
    world.observe("ball", Vector3d(0.4, 0, 0.03), 0.1 * i);
    world.update(0.1 * i);
  }
  // Attempts at 0, 0.2, 0.6, 1.4, 3.0, 6.2, then every 5 s: 11 in 30 s, where a retry every 0.2 s made 150.
  const std::size_t tries = mobee.starting("mk").size();
  CHECK(tries >= 9);
  CHECK(tries <= 12);
  CHECK(lines.size() == 3);  // first sight, MoBeE failing, mk failing: once each
  CHECK(std::count_if(lines.begin(), lines.end(), [](const std::string& l) {
          return l.find("not logged until it answers again") != std::string::npos;
        }) == 1);
  // Back: the next attempt, at most 5 s later, makes the object, and the log says MoBeE answers again.
  mobee.fail = false;
  for (int i = 300; i < 360 && world.object("ball")->name.empty(); ++i)
    world.observe("ball", Vector3d(0.4, 0, 0.03), 0.1 * i);
  CHECK(world.object("ball")->name == "sph1");
  CHECK(
      std::any_of(lines.begin(), lines.end(), [](const std::string& l) { return l == "/MoBeE/world answers again"; }));
  CHECK(std::any_of(lines.begin(), lines.end(), [&](const std::string& l) {
    return l.find(std::string("after ").append(std::to_string(tries)).append(" failed attempts")) != std::string::npos;
  }));
}

TEST_CASE("bridge grasp: cls once when the hand nears the target, opn on release", "[bridge][grasp]") {
  test::RecordingRpc hand, grasper;
  robot_bridge::Grasp grasp(hand.rpc(), grasper.rpc());  // 5 cm, polled every 0.1 s
  const Vector3d object(0.4, 0.0, 0.03);
  auto target = std::make_optional(std::make_pair(std::string("ball"), object));

  // No target: nothing is polled.
  grasp.update(std::nullopt, 0);
  CHECK(hand.requests.empty());

  // The hand approaches from 30 cm at 5 cm per poll.
  double t = 0;
  for (int i = 0; i < 8; ++i) {
    const double d = std::max(0.02, 0.32 - 0.05 * i);  // 32, 27, ... 7, then 2 cm
    hand.reply_to_get = cgpip::yarp::Bottle{0.4 - d, 0.0, 0.03, 0.0, 0.0, -1.0};
    t += 0.15;
    grasp.update(target, t);
    grasp.update(target, t + 0.01);  // too soon for another poll
  }
  CHECK(hand.requests.size() >= 6);
  CHECK(hand.requests[0] == "get right_hand");
  CHECK(grasper.requests == std::vector<std::string>{"cls"});
  CHECK(grasp.closed());
  CHECK(*grasp.distance() <= 0.05 + 1e-9);

  // Closed: no more polls, no second cls.
  const std::size_t polls = hand.requests.size();
  grasp.update(target, t + 1);
  CHECK(hand.requests.size() == polls);

  // The object is no longer a target: opn.
  grasp.update(std::nullopt, t + 2);
  CHECK(grasper.requests == std::vector<std::string>{"cls", "opn"});
  CHECK_FALSE(grasp.closed());

  // And the explicit release of a closed hand.
  grasp.update(target, t + 3);
  CHECK(grasper.requests.back() == "cls");  // the hand is still there
  grasp.release("control");
  CHECK(grasper.requests.back() == "opn");
  grasp.release("again");  // open already: nothing
  CHECK(grasper.requests.size() == 4);
}

TEST_CASE("bridge grasp: a bad hand reply is logged and ignored", "[bridge][grasp]") {
  test::RecordingRpc hand, grasper;
  std::vector<std::string> lines;
  robot_bridge::Grasp grasp(hand.rpc(), grasper.rpc(), {}, [&](const std::string& l) { lines.push_back(l); });
  hand.reply_to_get = cgpip::yarp::Bottle{"Handler encountered a problem :-("};
  grasp.update(std::make_pair(std::string("ball"), Vector3d(0, 0, 0)), 1);
  CHECK(grasper.requests.empty());
  REQUIRE(lines.size() == 1);
  CHECK(lines[0].find("unexpected reply") != std::string::npos);
}
