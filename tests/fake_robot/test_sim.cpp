// `cgpip sim` in-process, driven as a client over loopback with cgpip::yarp: its name server, stereo cameras,
// joint states, MoBeE world and arm, LEOGrasper, the log, the ground-truth writers; and the form of every
// exchange against the real YARP 3.7.2 traffic in tests/data/yarp-3.7.2.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cgpip/fake_robot/scene.hpp"
#include "cgpip/fake_robot/simulator.hpp"
#include "cgpip/fake_robot/world.hpp"
#include "cgpip/fake_robot/writers.hpp"
#include "cgpip/yarp/name_client.hpp"
#include "cgpip/yarp/name_server.hpp"
#include "cgpip/yarp/port.hpp"
#include "support/json_lines.hpp"
#include "support/sanitizer_slowdown.hpp"
#include "support/temp_dir.hpp"
#include "support/yarp_captures.hpp"

using namespace cgpip;
using namespace cgpip::yarp;
using cgpip::test::fixture;
using cgpip::test::form;
using cgpip::test::raw_exchange;
using Eigen::Vector3d;

namespace {

using cgpip::test::slow;

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// One raw indexed message as bytes (YarpInt(10), index, lengths, body), to compare byte forms.
struct RawFrame {
  std::string prefix;  // YarpInt(10) + the 10-byte index
  std::vector<std::int32_t> lengths;
  std::int32_t reply_length = 0;
  std::string body;
};
RawFrame read_raw_frame(ByteSource& in) {
  RawFrame f;
  f.prefix.resize(18);
  in.read(f.prefix.data(), 18, "prefix");
  const int n = static_cast<unsigned char>(f.prefix[8]);
  std::size_t total = 0;
  for (int i = 0; i < n; ++i) {
    f.lengths.push_back(in.read_int32("length"));
    total += static_cast<std::size_t>(f.lengths.back());
  }
  f.reply_length = in.read_int32("reply length");
  f.body = in.read_string(total, "body");
  return f;
}

// The fixture's first image frame, from the grabber's side.
RawFrame fixture_frame(const std::string& file) {
  const std::string c2s = fixture(file);
  MemorySource in(c2s);
  read_handshake(in);
  return read_raw_frame(in);
}

// Same form as a real grabber frame: same index and blocks, an envelope "D <seq> <time>", the same header.
void check_frame_form(const RawFrame& ours, const RawFrame& real) {
  CHECK(ours.prefix == real.prefix);  // YarpInt(10), 3 blocks, one reply slot, FF x 8
  REQUIRE(ours.lengths.size() == 3);
  CHECK(ours.lengths[1] == real.lengths[1]);  // the 60-byte header
  CHECK(ours.lengths[2] == real.lengths[2]);  // 230400 pixel bytes
  CHECK(ours.reply_length == real.reply_length);
  // Block 0: [len] 7E 00 00 01 and the NUL-terminated envelope command.
  const std::string cmd = ours.body.substr(0, static_cast<std::size_t>(ours.lengths[0]));
  CHECK(cmd.substr(4, 4) == real.body.substr(4, 4));
  CHECK(get_int32(cmd.data()) == static_cast<std::int32_t>(cmd.size()) - 8);
  CHECK(cmd.back() == '\0');
  CHECK(std::regex_match(cmd.substr(8, cmd.size() - 9), std::regex("D [0-9]+ [0-9]+(\\.[0-9]+)?")));
  const std::string real_header = real.body.substr(static_cast<std::size_t>(real.lengths[0]), 60);
  CHECK(ours.body.substr(cmd.size(), 60) == real_header);
}

struct RunningSim {
  explicit RunningSim(double fps = 20) {
    options.yarp_port = 0;
    options.fps = fps;
    options.log = tmp.path() / "log.jsonl";
    options.yarp_conf_dir = tmp.path() / "conf";
    sim = std::make_unique<fake_robot::Simulator>(options);
    sim->start();
    names = std::make_unique<NameClient>(sim->name_server());
  }
  ~RunningSim() { sim->stop(); }
  std::vector<nlohmann::json> log_lines() const { return cgpip::test::read_json_lines(options.log); }
  Contact contact(const std::string& name) const {
    auto c = names->query(name);
    REQUIRE(c);
    return *c;
  }
  cgpip::test::TempDir tmp{"test_sim"};  // first, so that it goes last, after the simulator
  fake_robot::SimOptions options;
  std::unique_ptr<fake_robot::Simulator> sim;
  std::unique_ptr<NameClient> names;
};

// Reads until a left and a right frame with the same stamp have arrived.
std::pair<Message, Message> stereo_pair(StreamReader& left, StreamReader& right) {
  std::map<std::string, Message> ls, rs;
  for (int i = 0; i < 40; ++i) {
    auto l = left.read(slow(Millis(3000)));
    auto r = right.read(slow(Millis(3000)));
    REQUIRE(l);
    REQUIRE(r);
    REQUIRE(l->envelope());
    REQUIRE(r->envelope());
    ls[*l->envelope()] = *l;
    rs[*r->envelope()] = *r;
    for (const auto& [stamp, m] : ls)
      if (rs.count(stamp)) return {m, rs.at(stamp)};
  }
  FAIL("no left and right frames with the same stamp");
  return {};
}
}  // namespace

TEST_CASE("sim scene: the path, the head's motion and the views", "[sim][scene]") {
  const fake_robot::Scene scene;
  // The documented path: an ellipse at (0.42, 0) with semi-axes 0.05 x 0.12, once a minute, on the table.
  CHECK((scene.object_position(0) - Vector3d(0.47, 0, 0.03)).norm() < 1e-12);
  CHECK((scene.object_position(15) - Vector3d(0.42, 0.12, 0.03)).norm() < 1e-12);
  CHECK((scene.object_position(60) - scene.object_position(0)).norm() < 1e-12);
  CHECK(scene.path_distance(scene.object_position(12.345)) < 2e-4);
  CHECK(scene.path_distance(Vector3d(0.42, 0, 0.03)) == Approx(0.05).margin(1e-3));
  // Over ten minutes every joint stays within table 3.3 and the ball stays well inside both images.
  for (double t = 0; t < 600; t += 1.7) {
    const localise::Pose p = scene.pose_at(t);
    const auto v = localise::joint_vector(p);
    for (std::size_t i = 0; i < 9; ++i) {
      CHECK(v[i] >= localise::kJointLimits[i].min);
      CHECK(v[i] <= localise::kJointLimits[i].max);
    }
    for (auto eye : {localise::Eye::left, localise::Eye::right})
      CHECK(scene.ball_in_view(scene.object_position(t), p, eye, 20));
  }
  // The rendered mask's centroid is where the head model projects the ball's centre (perspective shifts an
  // ellipse's centroid only a little at this distance), and the frame shows an orange ball there.
  for (double t : {0.0, 7.0, 31.0}) {
    const localise::Pose p = scene.pose_at(t);
    const Vector3d ball = scene.object_position(t);
    for (auto eye : {localise::Eye::left, localise::Eye::right}) {
      const auto view = scene.render(ball, p, eye, 1);
      CHECK(view.image.size() == cv::Size(320, 240));
      const auto c = fake_robot::mask_centroid(view.mask);
      REQUIRE(c);
      CHECK((*c - *scene.model().project(ball, p, eye)).norm() < 0.5);
      const cv::Scalar inside = cv::mean(view.image, view.mask);
      CHECK(inside[2] > inside[0] + 100);  // red well above blue: orange
      CHECK(cv::countNonZero(view.mask) > 300);
      CHECK(cv::countNonZero(view.mask != scene.object_mask(ball, p, eye)) == 0);  // the fast mask is the same
    }
  }
}

TEST_CASE("sim world: MoBeE's replies, word for word", "[sim][world]") {
  fake_robot::World w;
  auto ask = [&](const std::string& text) { return w.handle(Bottle::from_text(text)).to_text(); };
  CHECK(ask("ls") == "");
  CHECK(ask("mk sph 0.03 0.4 0.0 0.03") == "sph1");
  CHECK(ask("mk sph 0.02 0.1 0.1 0.1") == "sph2");
  CHECK(ask("mk cyl 0.02 0.1 0.3 0.1 0.05") == "cyl1");
  CHECK(ask("mk box 0.1 0.1 0.1 0.3 -0.1 0.05") == "box1");
  CHECK(ask("mk cone 1 2 3") == "\"MK ERROR: Unknown geometry... use '(s)sph', '(s)cyl', or '(s)box'\"");
  CHECK(ask("ls") == "sph1 sph2 cyl1 box1");
  CHECK(ask("set sph1 0.41 0.02 0.035") == "\"Object sph1 found.\" \"Set Cartesian position of object.\"");
  CHECK(w.object("sph1")->position.isApprox(Vector3d(0.41, 0.02, 0.035)));
  CHECK(ask("set sph 2 0.5 0.5 0.5") == "\"Object sph2 found.\" \"Set Cartesian position of object.\"");  // two tokens
  CHECK(ask("set cup1 0 0 0") == "\"Object cup1 not found.\"");
  CHECK(w.object("sph1")->type == "obs");  // new objects are obstacles
  CHECK(ask("def sph1 tgt") == "\"Object sph1 found.\" \"Changed object type to 'target'.\"");
  CHECK(ask("def sph2 gho") == "\"Object sph2 found.\" \"Changed object type to 'ghost'.\"");
  CHECK(ask("def sph2 obs") == "\"Object sph2 found.\" \"Changed object type to 'obstacle'.\"");
  CHECK(ask("def sph2 what") == "\"Object sph2 found.\" \"Unknown definition, use 'obs' or 'tgt'.\"");
  CHECK(w.target()->name == "sph1");
  const Bottle got = w.handle(Bottle::from_text("get sph1"));
  REQUIRE(got.size() == 17);
  CHECK(got[0].as_string() == "Object sph1 found.");
  CHECK(got[1].is_float64());
  CHECK(got[13].as_double() == Approx(0.41));  // column-major: the translation is T[12..14]
  CHECK(got[16].as_double() == 1.0);
  CHECK(ask("rm sph2") == "\"Object sph2 found.\" \"Removed object\"");
  CHECK(ask("rm sph2") == "\"Object sph2 not found.\"");
  CHECK(ask("fly away") == "\"Unknown RPC command\"");
  CHECK(w.handle(Bottle::from_text("help"))[0].as_vocab() == vocab("many"));
  CHECK(ask("set sph1 oops") == "\"Object sph1 found.\" \"Set Cartesian position of object.\"");  // asDouble: 0
  CHECK(ask("clr") == "\"Removed all world objects\"");
  CHECK(ask("mk sph 0.03 0.4 0.0 0.03") == "sph1");  // counters were reset
  CHECK(w.handle(Bottle{}).empty());

  fake_robot::Hand hand({0, -0.2, 0.1}, 0.1);
  hand.step(1.0, Vector3d(0, 0.2, 0.1));
  CHECK((hand.position() - Vector3d(0, -0.1, 0.1)).norm() < 1e-12);
  CHECK(hand.handle(Bottle::from_text("get right_hand")).to_text() == "0.0 -0.1 0.1 0.0 0.0 -1.0");
  CHECK(hand.handle(Bottle::from_text("list")).to_text() == "right_hand right_handpalm right_elbow");
  CHECK(hand.handle(Bottle::from_text("get left_foot")).to_text() == "\"Handler encountered a problem :-(\"");
  fake_robot::Grasper grasper;
  CHECK(grasper.handle(Bottle::from_text("cls")).to_text() == "OK");
  CHECK(grasper.state() == "closed");
  CHECK(grasper.handle(Bottle::from_text("xyz")).to_text() == "\"Unknown Command. Type help for more information.\"");
}

TEST_CASE("sim: name server, stereo frames, joint states and RPC over loopback", "[sim][loopback]") {
  RunningSim rs;
  // yarp.conf names the name server.
  const auto conf = read_yarp_conf(rs.options.yarp_conf_dir / "yarp.conf");
  REQUIRE(conf);
  CHECK(conf->port == rs.sim->name_server().port);
  for (const auto& name : rs.sim->port_names()) {
    INFO(name);
    const Contact c = rs.contact(name);
    CHECK(c.host == "127.0.0.1");
    CHECK(c.carrier == "tcp");
  }
  CHECK(rs.sim->port_names()[0] == "/icub/cam/left");
  CHECK(rs.sim->port_names()[6] == "/icub/right_arm/grasp");

  SECTION("stereo frames share a stamp and show the ball where the head model projects it") {
    StreamReader left = StreamReader::open(*rs.names, "/icub/cam/left", "reader_left");
    StreamReader right = StreamReader::open(*rs.names, "/icub/cam/right", "reader_right",
                                            {Carrier::tcp, YarpVersion::v3, slow(Millis(3000))});
    const auto [l, r] = stereo_pair(left, right);
    const Stamp stamp = *Stamp::parse(*l.envelope());
    const double t = rs.sim->sim_time(stamp.time);
    CHECK(t >= 0);
    CHECK(t < 10);
    const auto& scene = rs.sim->scene();
    const localise::Pose pose = scene.pose_at(t);
    const Vector3d ball = scene.object_position(t);
    for (auto [m, eye] : {std::pair{&l, localise::Eye::left}, std::pair{&r, localise::Eye::right}}) {
      ImageHeader h;
      const cv::Mat image = decode_image(m->payload, &h);
      CHECK(h.pixel_code == pixel::rgb);
      CHECK(image.size() == cv::Size(320, 240));
      // The frame is the scene at the stamp's instant: the same picture up to the sensor noise.
      const auto truth = scene.render(ball, pose, eye, 12345);
      cv::Mat diff;
      cv::absdiff(image, truth.image, diff);
      CHECK(cv::mean(diff)[0] < 4);
      CHECK(cv::mean(image, truth.mask)[2] > cv::mean(image, truth.mask)[0] + 100);
      CHECK((*fake_robot::mask_centroid(truth.mask) - *scene.model().project(ball, pose, eye)).norm() < 0.5);
    }
  }

  SECTION("head and torso states: the joints of the stamp's instant") {
    StreamReader head = StreamReader::open(*rs.names, "/icub/head/state:o", "reader_head");
    StreamReader torso = StreamReader::open(*rs.names, "/icub/torso/state:o", "reader_torso");
    for (auto [reader, count] : {std::pair{&head, 6}, std::pair{&torso, 3}}) {
      auto m = reader->read(slow(Millis(3000)));
      REQUIRE(m);
      REQUIRE(m->envelope());
      const Stamp stamp = *Stamp::parse(*m->envelope());
      const Bottle b = Bottle::decode(m->payload);
      REQUIRE(b.size() == static_cast<std::size_t>(count));
      CHECK(b.sub_tag(YarpVersion::v3) == tag::float64_v3);  // doubles, as the iCub's state ports send them
      const localise::Pose pose = rs.sim->scene().pose_at(rs.sim->sim_time(stamp.time));
      for (int i = 0; i < count; ++i) {
        const double want = count == 6 ? pose.head[i] : pose.torso[i];
        CHECK(b[i].as_double() == Approx(want).margin(1e-3));  // the stamp's "%.15g" keeps 10 us of time
      }
    }
  }

  SECTION("MoBeE world, arm and grasper over text_ack and tcp, and the log") {
    OutputConnection text = OutputConnection::open(*rs.names, "/MoBeE/world", "anon_rpc", {Carrier::text_ack});
    OutputConnection tcp = OutputConnection::open(*rs.names, "/MoBeE/world", "anon_rpc2", {Carrier::tcp});
    OutputConnection arm = OutputConnection::open(*rs.names, "/MoBeE/right_arm/rpc", "anon_arm", {Carrier::text_ack});
    OutputConnection grasp = OutputConnection::open(*rs.names, "/icub/right_arm/grasp", "anon_grasp", {Carrier::tcp});
    const Vector3d truth = rs.sim->scene().object_position(rs.sim->now());
    std::ostringstream mk;
    mk << "mk sph 0.03 " << truth.x() << " " << truth.y() << " " << truth.z();
    CHECK(text.rpc(Bottle::from_text(mk.str())).to_text() == "sph1");
    CHECK(tcp.rpc(Bottle{"set", "sph1", truth.x() + 0.001, truth.y(), truth.z()}).to_text() ==
          "\"Object sph1 found.\" \"Set Cartesian position of object.\"");
    CHECK(text.rpc(Bottle::from_text("get sph1")).size() == 17);
    CHECK(arm.rpc(Bottle::from_text("list")).to_text() == "right_hand right_handpalm right_elbow");
    const Bottle h0 = arm.rpc(Bottle::from_text("get right_hand"));
    REQUIRE(h0.size() == 6);
    const Vector3d hand0(h0[0].as_double(), h0[1].as_double(), h0[2].as_double());
    CHECK((hand0 - rs.options.hand_rest).norm() < 1e-9);  // no target yet: the hand rests
    const Vector3d target = rs.sim->world().object("sph1")->position;
    CHECK(tcp.rpc(Bottle::from_text("def sph1 tgt")).to_text() ==
          "\"Object sph1 found.\" \"Changed object type to 'target'.\"");
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    const Bottle h1 = arm.rpc(Bottle{"get", "right_hand"});
    const Vector3d hand1(h1[0].as_double(), h1[1].as_double(), h1[2].as_double());
    CHECK((hand0 - target).norm() - (hand1 - target).norm() > 0.03);  // 0.1 m/s for 0.6 s
    CHECK(grasp.rpc(Bottle::from_text("cls")).to_text() == "OK");
    CHECK(rs.sim->grasp_state() == "closed");
    CHECK(text.rpc(Bottle::from_text("rm sph1")).to_text() == "\"Object sph1 found.\" \"Removed object\"");
    text.close();
    tcp.close();
    arm.close();
    grasp.close();

    const auto lines = rs.log_lines();
    REQUIRE(lines.size() == 9);
    CHECK(lines[0]["port"] == "/MoBeE/world");
    CHECK(lines[0]["command"] == "mk");
    CHECK(lines[0]["reply"] == "sph1");
    CHECK(lines[0]["error"].get<double>() < 0.01);  // made where the ball was, a moment ago
    const auto& set = lines[1];
    CHECK(set["command"] == "set");
    REQUIRE(set["arguments"].size() == 4);
    CHECK(set["arguments"][0] == "sph1");
    CHECK(set["arguments"][1].get<double>() == Approx(truth.x() + 0.001));
    CHECK(set["position"][0].get<double>() == Approx(truth.x() + 0.001));
    CHECK(set["true_position"].size() == 3);
    CHECK(set["error"].get<double>() < 0.01);
    CHECK(set["path_distance"].get<double>() < 0.002);
    CHECK(set["time"].get<double>() > 1e9);  // epoch seconds, as the stamps
    CHECK(lines[7]["port"] == "/icub/right_arm/grasp");
    CHECK(lines[7]["command"] == "cls");
    CHECK(lines[7]["reply"] == "OK");
  }
}

TEST_CASE("sim --yarp: registers with a name server already running, and speaks YARP 4 when asked", "[sim][v4]") {
  NameServer external;  // stands where a real yarpserver would
  cgpip::test::TempDir tmp{"test_sim_external"};
  fake_robot::SimOptions options;
  options.external_name_server = external.address();
  options.yarp_version = YarpVersion::v4;
  options.fps = 20;
  options.yarp_conf_dir = tmp.path() / "conf";
  {
    fake_robot::Simulator sim(options);
    sim.start();
    CHECK(sim.name_server() == external.address());
    const auto conf = read_yarp_conf(options.yarp_conf_dir / "yarp.conf");
    REQUIRE(conf);
    CHECK(conf->port == external.port());  // yarp.conf names the server the ports are registered with
    for (const auto& name : sim.port_names()) CHECK(external.lookup(name));
    NameClient names(external.address());
    // A reader that expects 3.x: the head state's floats come under 4.0's tags, and its connection learns so.
    StreamReader head = StreamReader::open(names, "/icub/head/state:o", "reader_head",
                                           {Carrier::tcp, YarpVersion::v3, slow(Millis(3000))});
    auto m = head.read(slow(Millis(3000)));
    REQUIRE(m);
    CHECK(version_evidence(m->payload) == YarpVersion::v4);
    CHECK(head.version() == YarpVersion::v4);
    CHECK(Bottle::decode(m->payload, head.version()).size() == 6);
    CHECK_THROWS_AS(Bottle::decode(m->payload, YarpVersion::v3), ProtocolError);
    sim.stop();
    for (const auto& name : sim.port_names()) CHECK_FALSE(external.lookup(name));  // unregistered as they close
  }
  // A name server that is not there is named in the error.
  const int gone = external.port();
  external.stop();
  options.external_name_server = NameServerAddress{"127.0.0.1", gone, "yarp"};
  fake_robot::Simulator sim(options);
  try {
    sim.start();
    FAIL("started without its name server");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Catch::Contains("cannot reach the name server at 127.0.0.1:" + std::to_string(gone)));
  }
}

TEST_CASE("sim: every exchange has the form of the real YARP 3.7.2 traffic", "[sim][fixture]") {
  RunningSim rs;
  const int ns = rs.sim->name_server().port;

  SECTION("name server: query known and unknown") {
    const Contact left = rs.contact("/icub/cam/left");
    const std::string query = replace_all(fixture("nameserver/query_known.c2s.bin"), "/cap/foo", "/icub/cam/left");
    const std::string got = raw_exchange(ns, query);
    const std::string want = replace_all(fixture("nameserver/query_known.s2c.bin"), "/cap/foo", "/icub/cam/left");
    CHECK(form(got) == form(want));
    CHECK(got.find("port " + std::to_string(left.port) + " ") != std::string::npos);
    CHECK(raw_exchange(ns, fixture("nameserver/query_unknown.c2s.bin")) == fixture("nameserver/query_unknown.s2c.bin"));
  }

  SECTION("rpc: yarp rpc's bytes to /MoBeE/world get MoBeE's reply in the real reply form") {
    const Contact world = rs.contact("/MoBeE/world");
    const std::string want = fixture("data/rpc_reply_tcp.s2c.bin");
    const std::string got = raw_exchange(world.port, fixture("data/rpc_reply_tcp.c2s.bin"));
    CHECK(parse_yarp_int(got.substr(0, 8), "port") == world.port);
    MemorySource in(std::string_view(got).substr(8));
    const Bottle reply = Bottle::read_from(in);
    CHECK(reply.to_text() == "\"Object cup1 not found.\"");
    // As in the capture: the reply's raw bytes without an index, then the acks (of the request and of q).
    CHECK(in.rest() == std::string_view(want).substr(want.size() - 16));
    CHECK(get_int32(got.data() + 8) == (tag::list | tag::string));  // a Bottle, LIST|sub first
  }

  SECTION("frames to a reverse reader, tcp and fast_tcp, have the grabber's form") {
    const Contact left = rs.contact("/icub/cam/left");
    for (auto [carrier, file] : {std::pair{Carrier::tcp, "data/image_tcp_2frames.c2s.bin"},
                                 std::pair{Carrier::fast_tcp, "data/image_fast_tcp_2frames.c2s.bin"}}) {
      INFO(file);
      Socket s = Socket::connect("127.0.0.1", left.port, slow(Millis(3000)));
      s.write_all(encode_handshake(carrier, "raw_reader"));
      CHECK(read_yarp_int(s, "handshake reply") == left.port);
      Message r;
      r.command = PortCommand::simple('r');
      s.write_all(encode_message(r));
      if (carrier == Carrier::tcp) read_ack(s);
      const RawFrame real = fixture_frame(file);
      for (int i = 0; i < 2; ++i) {
        const RawFrame ours = read_raw_frame(s);
        check_frame_form(ours, real);
        if (carrier == Carrier::tcp) s.write_all(encode_ack());  // as yarp read does
      }
    }
  }

  SECTION("yarp connect /icub/cam/left /ours: admin reply form, then frames like the grabber's") {
    Listener raw = Listener::bind("127.0.0.1", 0);
    rs.names->register_port("/cap/img", "tcp", "127.0.0.1", raw.port());
    const Contact left = rs.contact("/icub/cam/left");
    const std::string c2s = replace_all(fixture("admin/add_tcp.c2s.bin"), "tcp://cap/r", "tcp://cap/img");
    std::string got;
    std::thread admin([&] { got = raw_exchange(left.port, c2s); });
    auto s = raw.accept(slow(Millis(5000)));
    REQUIRE(s);
    // The sim's output opens as YARP's does: tcp magic and its own port name.
    const std::string real_c2s = fixture("data/image_tcp_2frames.c2s.bin");
    MemorySource real_in(real_c2s);
    const Handshake real_h = read_handshake(real_in);
    const Handshake h = read_handshake(*s);
    CHECK(h.carrier == real_h.carrier);
    CHECK(h.sender == "/icub/cam/left");
    s->write_all(yarp_int(raw.port()));
    const RawFrame real = fixture_frame("data/image_tcp_2frames.c2s.bin");
    const RawFrame ours = read_raw_frame(*s);
    check_frame_form(ours, real);
    s->write_all(encode_ack());
    admin.join();
    CHECK(got == replace_all(replace_all(fixture("admin/add_tcp.s2c.bin"), "/cap/w", "/icub/cam/left"), "tcp://cap/r",
                             "tcp://cap/img"));
    rs.names->unregister("/cap/img");
  }
}

TEST_CASE("sim: malformed requests and readers that vanish mid-frame leave it running", "[sim][malformed]") {
  RunningSim rs;
  const Contact world = rs.contact("/MoBeE/world");
  const Contact left = rs.contact("/icub/cam/left");
  {
    // Garbage instead of a handshake, a truncated message, and an unbalanced text request.
    Socket a = Socket::connect("127.0.0.1", world.port, slow(Millis(2000)));
    a.write_all("GET / HTTP/1.0\r\n\r\n");
    Socket b = Socket::connect("127.0.0.1", world.port, slow(Millis(2000)));
    b.write_all(encode_handshake(Carrier::tcp, "bad") + yarp_int(10) + std::string("\x01\x01\xff\xff", 4));
    OutputConnection c =
        OutputConnection::open(world, "bad_text", {Carrier::text_ack, YarpVersion::v3, slow(Millis(1000))});
    c.socket().write_all("d\r\nmk (sph\r\n");
    c.socket().close();
  }
  for (int round = 0; round < 2; ++round) {
    // A reader that takes a few bytes of a frame and hangs up.
    Socket s = Socket::connect("127.0.0.1", left.port, slow(Millis(3000)));
    s.write_all(encode_handshake(Carrier::fast_tcp, "quitter"));
    read_yarp_int(s, "handshake reply");
    Message r;
    r.command = PortCommand::simple('r');
    s.write_all(encode_message(r));
    char some[100];
    s.read(some, sizeof some, "part of a frame");
    s.close();
  }
  // Still serving: RPC answers and a new reader gets whole frames.
  OutputConnection rpc = OutputConnection::open(world, "after", {Carrier::tcp});
  CHECK(rpc.rpc(Bottle::from_text("mk sph 0.03 0.4 0 0.03")).to_text() == "sph1");
  StreamReader reader = StreamReader::open(left, "survivor");
  for (int i = 0; i < 2; ++i) {
    auto m = reader.read(slow(Millis(3000)));
    REQUIRE(m);
    CHECK(decode_image(m->payload).size() == cv::Size(320, 240));
  }
  CHECK(rs.sim->running());
}

TEST_CASE("sim writers: localisation samples, a dataset folder, the calibration", "[sim][writers]") {
  const fake_robot::Scene scene;
  SECTION("samples") {
    const cgpip::test::TempDir tmp("test_sim");
    const auto file = tmp.path() / "samples.csv";
    fake_robot::SampleOptions o;
    o.count = 60;
    o.seed = 3;
    o.poses = GENERATE(fake_robot::SamplePoses::operating, fake_robot::SamplePoses::random);
    const bool operating = o.poses == fake_robot::SamplePoses::operating;
    INFO((operating ? "operating" : "random") << " poses");
    const fake_robot::SampleWorkspace w =
        operating ? fake_robot::operating_workspace(scene) : fake_robot::kRandomWorkspace;
    double torso_pitch_lo = 1e9, torso_pitch_hi = -1e9;
    const std::size_t tried = fake_robot::write_samples(scene, file, o);
    CHECK(tried >= 60);
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    CHECK(line == "xL,yL,xR,yR,neck0,neck1,neck2,eye0,eye1,eye2,torso0,torso1,torso2,X,Y,Z");
    int rows = 0;
    while (std::getline(in, line)) {
      std::vector<double> v;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
      REQUIRE(v.size() == 16);
      for (int i = 0; i < 4; ++i) CHECK(v[i] >= 0);
      CHECK(v[0] < 320);
      CHECK(v[1] < 240);
      std::array<double, 9> joints{};
      for (std::size_t j = 0; j < 9; ++j) {
        joints[j] = v[4 + j];
        CHECK(joints[j] >= localise::kJointLimits[j].min);
        CHECK(joints[j] <= localise::kJointLimits[j].max);
      }
      const Vector3d ball(v[13], v[14], v[15]);
      CHECK(ball.z() >= 0.03 - 1e-9);  // on or above the table
      CHECK(ball.x() >= w.x0);
      CHECK(ball.x() <= w.x1);
      CHECK(ball.y() >= w.y0);
      CHECK(ball.y() <= w.y1);
      CHECK(ball.z() <= 0.03 + w.z_above + 1e-9);
      torso_pitch_lo = std::min(torso_pitch_lo, joints[8]);
      torso_pitch_hi = std::max(torso_pitch_hi, joints[8]);
      if (operating) {
        // The sim's own looking-around (scene.hpp): torso pitch 20 +- 3, neck pitch -20 +- 3, eyes on the ball.
        CHECK(std::abs(joints[8] - 20) <= 3 + 1e-9);
        CHECK(std::abs(joints[0] + 20) <= 3 + 1e-9);
      }
      // The centroids triangulate to the ball's centre within a few millimetres.
      const auto tri = scene.model().triangulate({v[0], v[1]}, {v[2], v[3]}, localise::pose_from_vector(joints));
      REQUIRE(tri);
      CHECK((tri->point - ball).norm() < 0.005);
      ++rows;
    }
    CHECK(rows == 60);
    if (!operating) CHECK(torso_pitch_hi - torso_pitch_lo > 20);  // the whole range, not the operating slice
    // In memory, the same samples.
    const auto again = fake_robot::make_samples(scene, o);
    CHECK(again.size() == 60);
  }
  SECTION("sample poses by name") {
    CHECK(fake_robot::parse_sample_poses("operating") == fake_robot::SamplePoses::operating);
    CHECK(fake_robot::parse_sample_poses("random") == fake_robot::SamplePoses::random);
    CHECK_THROWS_AS(fake_robot::parse_sample_poses("whole"), std::invalid_argument);
    CHECK(fake_robot::SampleOptions{}.poses == fake_robot::SamplePoses::operating);
  }
  SECTION("dataset folder") {
    const cgpip::test::TempDir tmp("test_sim");
    const auto dir = tmp.path() / "dataset";
    CHECK(fake_robot::write_dataset(scene, dir, {3, 2, 5}) == 5);
    std::size_t images = 0;
    for (const auto& sub : {std::filesystem::path("."), std::filesystem::path("validation")}) {
      for (const auto& e : std::filesystem::directory_iterator(dir / sub / "images")) {
        const cv::Mat image = cv::imread(e.path().string(), cv::IMREAD_UNCHANGED);
        const cv::Mat mask = cv::imread((dir / sub / "masks" / e.path().filename()).string(), cv::IMREAD_UNCHANGED);
        REQUIRE(!image.empty());
        REQUIRE(!mask.empty());
        CHECK(image.type() == CV_8UC3);
        CHECK(mask.type() == CV_8UC1);
        CHECK(image.size() == mask.size());
        CHECK(cv::countNonZero(mask) > 100);
        CHECK(cv::countNonZero(mask == 255) == cv::countNonZero(mask));  // binary
        ++images;
      }
    }
    CHECK(images == 5);
    CHECK(std::filesystem::exists(dir / "validation" / "masks" / "sim_004.png"));
  }
  SECTION("calibration") {
    const cgpip::test::TempDir tmp("test_sim");
    const auto file = tmp.path() / "calibration.json";
    localise::save_calibration(file, scene.model().calibration());
    CHECK(localise::load_calibration(file) == scene.model().calibration());
  }
}
