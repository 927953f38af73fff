#pragma once
// `cgpip sim`: a simulated iCub on loopback, over the real YARP wire protocol (cgpip::yarp), so the bridge can
// be tested end to end exactly as it talks to the robot. It serves:
//   - a name server (the yarpserver text protocol) on options.yarp_port, and optionally a yarp.conf naming it;
//   - /<robot>/cam/left and /<robot>/cam/right: RGB 320x240 frames of the Scene at options.fps, each with a
//     Stamp envelope "seq time"; the left and right frames of one instant carry the same stamp. Readers connect
//     with a reverse connection ('r', tcp or fast_tcp) or are connected by `yarp connect` (admin [add]);
//   - /<robot>/head/state:o (6 doubles) and /<robot>/torso/state:o (3 doubles), in degrees, at the same rate
//     and with the same stamp as the frames of that instant (so a reader can pair joints and frames exactly);
//   - /MoBeE/world, /MoBeE/right_arm/rpc and /<robot>/right_arm/grasp (see world.hpp), over tcp ('d') and
//     text_ack (`yarp rpc`-style) connections alike.
// Time: t = seconds since start() on a steady clock; stamps carry start_epoch() + t (like YARP's yarp::os::Time::now()).
// Every RPC request is appended to options.log as one JSON object per line:
//   {"time": epoch s, "t": sim s, "port": "/MoBeE/world", "command": "set", "arguments": ["sph1", 0.4, 0, 0.03],
//    "request": "set sph1 0.4 0 0.03", "reply": "\"Object sph1 found.\" ...", "true_position": [x, y, z],
//    "hand": [x, y, z]}
// and for `set`/`mk` also "position" (what was sent), "error" (its distance to true_position) and
// "path_distance" (its distance to the nearest point of the whole path).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cgpip/fake_robot/scene.hpp"
#include "cgpip/fake_robot/world.hpp"
#include "cgpip/localise/head_model.hpp"
#include "cgpip/yarp/name_client.hpp"

namespace cgpip::yarp {
class NameServer;
class Port;
}  // namespace cgpip::yarp

namespace cgpip::fake_robot {

struct SimOptions {
  std::string robot = "icub";
  std::string host = "127.0.0.1";                       // where every port listens and what it registers
  int yarp_port = cgpip::yarp::kDefaultNameServerPort;  // the name server's port; 0 = any free port
  // An external name server (a real yarpserver) to register with instead of running one: real YARP tools and
  // modules then share the simulator's ports.
  std::optional<cgpip::yarp::NameServerAddress> external_name_server;
  cgpip::yarp::YarpVersion yarp_version = cgpip::yarp::YarpVersion::v3;  // of the Bottles the ports send
  double fps = 10;
  // 0: one grabber for both eyes, whose frames share their counter and stamp. Above 0 (seconds, under a frame
  // period): the right eye is a grabber of its own, as on a robot whose two cameras run free. It counts its own
  // frames and takes each one later than the left by an offset that drifts from 0 to camera_skew and back
  // over kSkewCycle, so a reader must pair the two by their stamps.
  double camera_skew = 0;
  static constexpr double kSkewCycle = 10.0;
  std::filesystem::path log;            // RPC log (JSON lines); empty = none
  std::filesystem::path yarp_conf_dir;  // write <dir>/yarp.conf naming the name server; empty = don't
  localise::Calibration calibration;
  SceneOptions scene;
  double hand_speed = 0.10;                          // m/s
  Eigen::Vector3d hand_rest{0.15, -0.25, 0.12};      // root frame, to the robot's right
  std::uint64_t seed = 1;                            // sensor noise
  std::function<void(const std::string&)> on_event;  // human-readable events (may be called from any thread)
};

class Simulator {
 public:
  explicit Simulator(SimOptions options);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Opens the name server and the ports, then renders and streams until stop(). Throws (naming the port)
  // when a port cannot be opened, e.g. the name server's port is taken.
  void start();
  void stop();
  bool running() const { return running_; }

  cgpip::yarp::NameServerAddress name_server() const;
  const SimOptions& options() const { return options_; }
  const Scene& scene() const { return scene_; }
  std::vector<std::string> port_names() const;

  double start_epoch() const { return start_epoch_; }
  double now() const;                                                   // sim seconds since start
  double sim_time(double epoch) const { return epoch - start_epoch_; }  // of a stamp's time

  Eigen::Vector3d hand_position() const { return hand_.position(); }
  std::string grasp_state() const { return grasper_.state(); }
  const World& world() const { return world_; }
  std::uint64_t frames() const { return frames_; }
  std::uint64_t requests() const { return requests_; }

 private:
  class Publisher;
  void run();
  void tick(double t, std::int32_t seq);
  cgpip::yarp::Bottle serve(const std::string& port, const cgpip::yarp::Bottle& request,
                            const std::function<cgpip::yarp::Bottle(const cgpip::yarp::Bottle&)>& handler);
  void event(const std::string& line) const;

  SimOptions options_;
  Scene scene_;
  World world_;
  Hand hand_;
  Grasper grasper_;

  std::unique_ptr<cgpip::yarp::NameServer> name_server_;
  std::unique_ptr<cgpip::yarp::NameClient> names_;
  std::vector<std::unique_ptr<cgpip::yarp::Port>> ports_;
  std::vector<std::unique_ptr<Publisher>> publishers_;  // left, right, head, torso
  std::vector<std::vector<std::string>> last_outputs_;  // per publisher, to log connects and disconnects

  std::mutex log_mutex_;
  std::ofstream log_;

  std::atomic<bool> running_{false}, stopping_{false};
  std::thread thread_;
  double start_epoch_ = 0;
  std::int64_t start_steady_ns_ = 0;
  std::atomic<std::uint64_t> frames_{0}, requests_{0};
};

}  // namespace cgpip::fake_robot
