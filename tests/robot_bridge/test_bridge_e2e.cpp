// cgpip sim + cgpip bridge in one process, on loopback, over the real wire protocol: a colour filter for the
// ball, triangulated through the simulator's calibration, drives MoBeE's world and the grasper; a cut camera
// connection and a malformed frame leave the bridge running; and the learned localiser, trained on sim samples.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <mutex>
#include <thread>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "bridge_fixture.hpp"
#include "cgpip/datasets/planes.hpp"
#include "cgpip/fake_robot/simulator.hpp"
#include "cgpip/fake_robot/writers.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "cgpip/localise/localiser.hpp"
#include "cgpip/robot_bridge/blobs.hpp"
#include "cgpip/robot_bridge/bridge.hpp"
#include "cgpip/yarp/port.hpp"
#include "support/json_lines.hpp"
#include "support/sanitizer_slowdown.hpp"
#include "support/temp_dir.hpp"
#include "support/wait.hpp"

using namespace cgpip;
using namespace std::chrono_literals;
using cgpip::yarp::Bottle;
using cgpip::yarp::Millis;

namespace {

using cgpip::test::eventually;
using cgpip::test::kSlowdown;
using cgpip::test::read_json_lines;
using cgpip::test::slow;

// Runs a bridge on its own thread; stops and joins it at the end of the scope, also when a REQUIRE fails.
struct RunningBridge {
  std::atomic<bool> stop{false};
  std::thread thread;
  explicit RunningBridge(robot_bridge::Bridge& b) : thread([this, &b] { b.run(&stop); }) {}
  ~RunningBridge() {
    stop = true;
    if (thread.joinable()) thread.join();
  }
};

// Every log line, for the test to wait on.
struct Lines {
  std::mutex mutex;
  std::vector<std::string> lines;
  void add(const std::string& l) {
    std::lock_guard lock(mutex);
    lines.push_back(l);
    std::cerr << "  bridge: " << l << "\n";
  }
  std::size_t count(const std::string& part) {
    std::lock_guard lock(mutex);
    return static_cast<std::size_t>(std::count_if(
        lines.begin(), lines.end(), [&](const std::string& l) { return l.find(part) != std::string::npos; }));
  }
};

// /test/cam/left: relays the simulator's left camera to one reverse reader, speaking the wire protocol itself
// (and no admin commands, so the bridge reads it in reverse)
// (ROBOT-INTERFACES.md 1b, 1c) so that it can misbehave as a faulty grabber or a bad network would: one malformed frame (an
// image header promising more pixels than follow), or a frame cut off in the middle with the connection.
class Relay {
 public:
  Relay(cgpip::yarp::NameClient& names, const std::string& source)
      : listener_(cgpip::yarp::Listener::bind("127.0.0.1", 0)) {
    names.register_port("/test/cam/left", "tcp", "127.0.0.1", listener_.port());
    thread_ = std::thread([this, &names, source] {
      auto in = cgpip::yarp::StreamReader::open(names, source, "test_relay");
      std::optional<cgpip::yarp::Socket> client;
      while (!stop_) {
        if (!client) {
          if (auto s = listener_.accept(Millis(5))) {
            try {
              const auto h = cgpip::yarp::read_handshake(*s);
              s->write_all(cgpip::yarp::handshake_reply(h.carrier, h.sender, listener_.port()));
              // The reader's 'r' (fast_tcp: no acks either way); anything else, such as an admin [add], is hung up on.
              if (cgpip::yarp::read_message(*s).command.key == 'r') client = std::move(*s);
            } catch (const std::exception&) {}
          }
        }
        std::optional<cgpip::yarp::Message> m;
        try {
          m = in.read(Millis(200));
        } catch (const cgpip::yarp::TimeoutError&) {
          continue;
        }
        if (!m) return;
        if (!client) continue;
        try {
          std::string bytes;
          if (truncate_.exchange(false)) {
            bytes = cgpip::yarp::encode_message(*m);
            client->write_all(std::string_view(bytes).substr(0, bytes.size() / 2));
            client.reset();  // closes: the reader sees EOF inside the message
            continue;
          }
          if (corrupt_.exchange(false)) {
            m->payload.resize(m->payload.size() / 2);
            m->block_sizes.clear();
          }
          client->write_all(cgpip::yarp::encode_message(*m));
        } catch (const std::exception&) {
          client.reset();  // the reader went away; wait for the next one
        }
      }
    });
  }
  ~Relay() {
    stop_ = true;
    thread_.join();
  }
  void corrupt_next() { corrupt_ = true; }
  void truncate_next() { truncate_ = true; }

 private:
  cgpip::yarp::Listener listener_;
  std::atomic<bool> stop_{false}, corrupt_{false}, truncate_{false};
  std::thread thread_;
};

fake_robot::SimOptions logged_sim_options(const std::filesystem::path& dir) {
  fake_robot::SimOptions so;
  so.yarp_port = 0;
  so.fps = 10;
  so.log = dir / "world.jsonl";
  return so;
}

// What both end-to-end tests start from: the ball filter exported, and a 10 fps simulator (not yet
// started) that logs its world.
struct BallWorld {
  test::TempDir dir;
  std::filesystem::path export_dir;
  fake_robot::SimOptions so;
  fake_robot::Simulator simulator;
  explicit BallWorld(const std::string& purpose)
      : dir(purpose), export_dir(dir.path() / "ball"), so(logged_sim_options(dir.path())), simulator(so) {
    test::export_ball_filter(export_dir);
  }
  // The bridge on this world: the ball filter, the simulator's name server, its events into `lines`, and
  // its timeouts stretched under sanitizers.
  robot_bridge::BridgeOptions bridge_options(Lines& lines) const {
    robot_bridge::BridgeOptions bo;
    bo.silence = slow(bo.silence);
    bo.world.forget_after *= kSlowdown;
    bo.yarp = simulator.name_server();
    bo.filters = {{"ball", export_dir}};
    bo.min_area = 30;
    bo.log = [&lines](const std::string& l) { lines.add(l); };
    return bo;
  }
};

}  // namespace

TEST_CASE("bridge end to end: sim + bridge, world positions, grasp, faults", "[bridge][e2e]") {
  BallWorld world("bridge_e2e");
  const test::TempDir& dir = world.dir;
  const fake_robot::SimOptions& so = world.so;
  fake_robot::Simulator& simulator = world.simulator;

  // The filter finds the ball: against the simulator's exact mask on one frame.
  {
    const double t = 3;
    const auto view = simulator.scene().render(simulator.scene().object_position(t), simulator.scene().pose_at(t),
                                               localise::Eye::left, 7);
    const Genome g = test::ball_colour_genome();
    const cv::Mat out = run_program(decode(g), frame_to_planes(view.image));
    const cv::Mat mask = out > g.threshold;
    const double both = cv::countNonZero(mask & view.mask), either = cv::countNonZero(mask | view.mask);
    INFO("IoU " << both / either);
    CHECK(both / either > 0.9);
  }

  simulator.start();
  cgpip::yarp::NameClient names(simulator.name_server());
  Relay relay(names, "/icub/cam/left");

  Lines lines;
  robot_bridge::BridgeOptions bo = world.bridge_options(lines);
  bo.calibration_value = simulator.options().calibration;
  bo.left_port = "/test/cam/left";
  bo.record = dir.path() / "recorded";
  bo.record_interval = 0.5;
  const auto t0 = std::chrono::steady_clock::now();
  robot_bridge::Bridge bridge(bo);
  std::cerr << "bridge e2e: deployed in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
  RunningBridge running(bridge);

  // mk, then sets that follow the ball.
  REQUIRE(eventually([&] { return lines.count("mk ball -> sph1") == 1; }, slow(8000ms)));
  REQUIRE(eventually([&] { return simulator.world().object("sph1") && simulator.world().object("sph1")->sets >= 4; },
                     slow(8000ms)));

  // What the bridge publishes, read as `yarp read ... /cgpip/ball/position:o` would.
  {
    auto position = cgpip::yarp::StreamReader::open(names, "/cgpip/ball/position:o", "test_position");
    auto m = position.read(Millis(3000));
    REQUIRE(m);
    CHECK(m->envelope());
    const Bottle b = Bottle::decode(m->payload);
    INFO(b.to_text());
    REQUIRE(b.size() == 4);
    for (const auto& v : b) CHECK(v.is_int32());
    CHECK(b[0].as_int32() > b[2].as_int32());  // the left eye sees a near object further right
    auto mask = cgpip::yarp::StreamReader::open(names, "/cgpip/ball/mask:o", "test_mask");
    m = mask.read(Millis(3000));
    REQUIRE(m);
    const cv::Mat image = cgpip::yarp::decode_image(m->payload);
    CHECK(image.type() == CV_8UC1);
    CHECK(image.cols == 320);
    CHECK(cv::countNonZero(image) > 30);
  }

  // The right camera sends to the bridge's named input port, connected as `yarp connect` connects (an [add] on the
  // camera's admin); `yarp disconnect /icub/cam/right /cgpip/bridge/cam/right:i` cuts it by that name, and the
  // bridge leaves it cut until it is connected again.
  auto right_admin = [&](const Bottle& command) {
    auto admin = cgpip::yarp::OutputConnection::open(names, "/icub/cam/right", "admin", {cgpip::yarp::Carrier::tcp});
    const Bottle r = admin.admin(command);
    INFO(r.to_text());
    CHECK(r[0].as_int32() == 0);
  };
  CHECK(lines.count("reading /icub/cam/right on /cgpip/bridge/cam/right:i") == 1);
  right_admin(Bottle{"del", "/cgpip/bridge/cam/right:i"});
  CHECK(eventually([&] { return lines.count("/icub/cam/right stopped sending to /cgpip/bridge/cam/right:i") >= 1; },
                   slow(4000ms)));
  const auto cut_pairs = bridge.stats().pairs;
  std::this_thread::sleep_for(slow(3000ms));  // beyond `silence`: no reconnecting behind the operator's back
  CHECK(lines.count("reconnected to /icub/cam/right") == 0);
  CHECK(bridge.stats().pairs <= cut_pairs + 2);                       // right frames already queued may still pair
  right_admin(Bottle{"add", "fast_tcp://cgpip/bridge/cam/right:i"});  // yarp connect ... fast_tcp
  CHECK(eventually([&] { return bridge.stats().pairs >= cut_pairs + 5; }, slow(5000ms)));
  // A malformed frame on the left.
  relay.corrupt_next();
  CHECK(eventually([&] { return lines.count("bad frame from /test/cam/left") >= 1; }, slow(4000ms)));
  // A frame cut off with its connection.
  relay.truncate_next();
  CHECK(eventually([&] { return lines.count("/test/cam/left closed the connection") >= 1; }, slow(4000ms)));
  CHECK(eventually([&] { return lines.count("reconnected to /test/cam/left") >= 1; }, slow(4000ms)));
  const auto pairs = bridge.stats().pairs;
  CHECK(eventually([&] { return bridge.stats().pairs >= pairs + 10; }, slow(5000ms)));  // and it goes on

  // The control port, as `yarp rpc /cgpip/bridge/rpc` drives it.
  auto control =
      cgpip::yarp::OutputConnection::open(names, "/cgpip/bridge/rpc", "/test/rpc", {cgpip::yarp::Carrier::text_ack});
  Bottle r = control.rpc(Bottle{"def", "ball", "tgt"});
  CHECK(r.to_text().find("ok") == 0);
  CHECK(eventually([&] { return simulator.world().object("sph1") && simulator.world().object("sph1")->type == "tgt"; },
                   slow(2000ms)));
  const double hand_start = (simulator.hand_position() - simulator.scene().object_position(simulator.now())).norm();
  CHECK(eventually([&] { return simulator.grasp_state() == "closed"; }, slow(10000ms)));
  const double hand_end = (simulator.hand_position() - simulator.scene().object_position(simulator.now())).norm();
  CHECK(hand_end < hand_start);
  CHECK(hand_end < 0.08);

  r = control.rpc(Bottle{"list"});
  INFO(r.to_text());
  CHECK(r.to_text().find("ball") != std::string::npos);
  CHECK(r.to_text().find("sph1 tgt") != std::string::npos);
  CHECK(control.rpc(Bottle{"def", "nothing", "tgt"}).to_text().find("error") == 0);
  r = control.rpc(Bottle{"quit"});
  CHECK(r.to_text().find("ok") == 0);
  running.thread.join();  // `quit` ends run()
  const robot_bridge::BridgeStats stats = bridge.stats();
  std::cerr << "bridge e2e: " << stats.pairs << " pairs in " << stats.seconds << " s (" << stats.pairs_per_second()
            << " per second, the sim sends 10; " << stats.ms_per_pair() << " ms of processing each), "
            << stats.localised << " localised, " << stats.bad_frames << " bad frames, " << stats.reconnects
            << " reconnects\n";
  // The rate is reported above, not asserted: the machine is shared, and a sanitizer build is slower.
  CHECK(stats.pairs > 10);
  CHECK(stats.bad_frames >= 1);
  CHECK(stats.reconnects >= 1);              // the left camera's cut-off frame
  CHECK(simulator.grasp_state() == "open");  // stopping releases the hand
  simulator.stop();

  // The world log: mk first, then sets, all within 2 cm of the ball's true position.
  const auto entries = read_json_lines(so.log);
  std::vector<double> errors;
  std::size_t mk = 0, sets = 0, cls = 0;
  bool set_before_mk = false;
  for (const auto& e : entries) {
    const std::string cmd = e.value("command", "");
    if (e.value("port", "") == "/MoBeE/world" && (cmd == "mk" || cmd == "set")) {
      if (cmd == "mk") ++mk;
      if (cmd == "set") {
        ++sets;
        set_before_mk = set_before_mk || mk == 0;
      }
      errors.push_back(e.at("error").get<double>());
    }
    if (e.value("port", "").find("/grasp") != std::string::npos && cmd == "cls") ++cls;
  }
  CHECK(mk == 1);
  CHECK(sets >= 4);
  CHECK_FALSE(set_before_mk);
  CHECK(cls == 1);
  REQUIRE_FALSE(errors.empty());
  const double worst = *std::max_element(errors.begin(), errors.end());
  double mean = 0;
  for (double x : errors) mean += x;
  mean /= errors.size();
  std::cerr << "bridge e2e: " << errors.size() << " world positions, error vs truth mean " << mean * 1000 << " mm, max "
            << worst * 1000 << " mm\n";
  // The error is against the ball's position when the command arrives; at a sanitizer build's frame rate
  // (under 1 per second) the ball moves up to 1.3 cm between a frame and its `set`, so that bound is for
  // normal builds only.
  if (kSlowdown == 1) CHECK(worst < 0.02);

  // --record wrote a dataset folder: images and masks with the same names.
  const auto rec = dir.path() / "recorded" / "ball";
  std::size_t images = 0;
  for (const auto& f : std::filesystem::directory_iterator(rec / "images")) {
    ++images;
    CHECK(std::filesystem::exists(rec / "masks" / f.path().filename()));
  }
  CHECK(images >= 2);
}

// The learned localiser (thesis 3.5) end to end: trained in-process on samples the simulator collects in its
// operating regime (fake_robot::SamplePoses::operating), then run by the bridge on the sim's ball. A localiser trained on
// random poses over the whole joint range is ~2 cm off here, consistently (see writers.hpp); this one is not.
TEST_CASE("bridge end to end: learned localiser trained on operating-regime sim samples", "[bridge][e2e][localise]") {
  BallWorld world("bridge_e2e_learned");
  const test::TempDir& dir = world.dir;
  const fake_robot::SimOptions& so = world.so;
  fake_robot::Simulator& simulator = world.simulator;
  const fake_robot::Scene& scene = simulator.scene();

  const auto t0 = std::chrono::steady_clock::now();
  fake_robot::SampleOptions sample_options;
  sample_options.count = 1500;
  sample_options.seed = 5;
  sample_options.poses = fake_robot::SamplePoses::operating;
  std::vector<localise::Sample> samples;
  for (const auto& s : fake_robot::make_samples(scene, sample_options)) {
    localise::Sample x;
    x.pixels = {s.left.x(), s.left.y(), s.right.x(), s.right.y()};
    x.joints = localise::joint_vector(s.pose);
    x.position = s.position;
    samples.push_back(x);
  }
  localise::LocaliserSettings ls;
  ls.image_width = 320;
  ls.image_height = 240;
  ls.output_limits_from_data = true;
  ls.mlp.max_epochs = 1200;
  localise::LocaliserReport report;
  const auto localiser = localise::Localiser::train(samples, ls, &report);
  const auto model = dir.path() / "localiser.json";
  localiser.save(model);
  std::cerr << "bridge e2e learned: " << samples.size() << " samples, trained in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s; test MAE X "
            << report.test.axes[0].mae_mm << " Y " << report.test.axes[1].mae_mm << " Z " << report.test.axes[2].mae_mm
            << " mm, mean Euclidean " << report.test.mean_euclidean_mm << " mm\n";
  CHECK(report.test.mean_euclidean_mm < 10);

  // What the bridge feeds the localiser at an instant of the stream (the ball filter's blob centroids and the
  // state ports' joints) against the sample the writer would make for that instant: the same to a pixel.
  {
    const double t = 12.3;
    const auto ball = scene.object_position(t);
    const auto pose = scene.pose_at(t);
    const auto sample = fake_robot::make_sample(scene, ball, pose);
    REQUIRE(sample);
    const Genome g = test::ball_colour_genome();
    const auto program = decode(g);
    for (localise::Eye eye : {localise::Eye::left, localise::Eye::right}) {
      const auto view = scene.render(ball, pose, eye, 11);
      const cv::Mat mask = run_program(program, frame_to_planes(view.image)) > g.threshold;
      const auto blobs = robot_bridge::find_blobs(mask, 30);
      REQUIRE_FALSE(blobs.empty());
      const Eigen::Vector2d c(blobs[0].centroid.x, blobs[0].centroid.y);
      const Eigen::Vector2d want = eye == localise::Eye::left ? sample->left : sample->right;
      INFO("blob centroid " << c.transpose() << ", sample " << want.transpose());
      CHECK((c - want).norm() < 1.0);
    }
    const Eigen::Vector3d p = localiser.predict(
        {sample->left.x(), sample->left.y(), sample->right.x(), sample->right.y()}, localise::joint_vector(pose));
    INFO("predicted " << p.transpose() << ", truth " << ball.transpose());
    CHECK((p - ball).norm() < 0.02);
  }

  simulator.start();
  Lines lines;
  robot_bridge::BridgeOptions bo = world.bridge_options(lines);
  bo.localiser = model;
  {
    robot_bridge::Bridge bridge(bo);
    RunningBridge running(bridge);
    REQUIRE(eventually([&] { return lines.count("mk ball -> sph1") == 1; }, slow(8000ms)));
    REQUIRE(eventually([&] { return simulator.world().object("sph1") && simulator.world().object("sph1")->sets >= 6; },
                       slow(10000ms)));
  }
  simulator.stop();

  std::vector<double> errors, path;
  std::size_t mk = 0, sets = 0;
  for (const auto& e : read_json_lines(so.log)) {
    const std::string cmd = e.value("command", "");
    if (e.value("port", "") != "/MoBeE/world" || (cmd != "mk" && cmd != "set")) continue;
    (cmd == "mk" ? mk : sets) += 1;
    errors.push_back(e.at("error").get<double>());
    path.push_back(e.at("path_distance").get<double>());
  }
  CHECK(mk == 1);
  CHECK(sets >= 6);
  REQUIRE_FALSE(errors.empty());
  double mean = 0;
  for (double x : errors) mean += x;
  mean /= errors.size();
  const double worst = *std::max_element(errors.begin(), errors.end());
  const double worst_path = *std::max_element(path.begin(), path.end());
  std::cerr << "bridge e2e learned: " << errors.size() << " world positions, error vs truth mean " << mean * 1000
            << " mm, max " << worst * 1000 << " mm; max path distance " << worst_path * 1000 << " mm; "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s in all\n";
  if (kSlowdown == 1) CHECK(worst < 0.02);  // see the first end-to-end test
  CHECK(worst_path < 0.02);                 // the criterion: within 2 cm of the true path, at any frame rate
}
