#pragma once
// `cgpip bridge` as a library object: evolved filters on the iCub's cameras, their blobs
// published as icVision does, localised in 3D, placed in MoBeE's world model, and a grasp when the hand nears a
// target.
//
// Threads: one reader per input stream (left and right camera, head and torso state), each connecting to its
// port with a reverse fast_tcp connection and reconnecting (with a message) whenever the connection is cut or a
// frame is malformed; they hand their messages to the processing loop (run()), which pairs the frames by stamp,
// runs every filter on both, publishes, localises and drives the world model and the grasp. The control port's
// requests arrive on its own thread and take the same lock as one processing cycle.
//
// Ports (registered with the name server, so `yarp connect`/`yarp read` find them):
//   /cgpip/<NAME>/mask:o      the left eye's mask (mono image), with the left frame's envelope
//   /cgpip/<NAME>/position:o  icVision's form: int32 `xL yL xR yR` (box bottom-centres of the largest blobs),
//                             or `xL yL` when only the left eye sees one, with the envelope
//   /cgpip/bridge/rpc         control, `yarp rpc`-style: list, add NAME DIR, del NAME, def NAME tgt|obs, quit

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "cgpip/deploy/deploy_filter.hpp"
#include "cgpip/localise/head_model.hpp"
#include "cgpip/robot_bridge/blobs.hpp"
#include "cgpip/robot_bridge/grasp.hpp"
#include "cgpip/robot_bridge/localisation.hpp"
#include "cgpip/robot_bridge/recorder.hpp"
#include "cgpip/robot_bridge/rpc.hpp"
#include "cgpip/robot_bridge/stereo_pairing.hpp"
#include "cgpip/robot_bridge/world_model.hpp"
#include "cgpip/yarp/name_client.hpp"
#include "cgpip/yarp/port.hpp"

namespace cgpip::robot_bridge {

struct BridgeOptions {
  std::string robot = "icub";
  std::optional<cgpip::yarp::NameServerAddress> yarp;                  // nullopt: yarp.conf
  std::vector<std::pair<std::string, std::filesystem::path>> filters;  // NAME, FILTER_DIR
  // Folders (with what is below them) from which the control port's `add NAME DIR` may deploy: `add`
  // compiles and loads code, so a peer on the network must not name any folder it likes. Empty: `add` is off.
  std::vector<std::filesystem::path> allowed_dirs;
  std::filesystem::path localiser;                         // learned model (JSON), or
  std::filesystem::path calibration;                       // head-model calibration (JSON) for triangulation, or
  std::optional<localise::Calibration> calibration_value;  // the same in-process
  int min_area = 50;
  std::vector<std::string> targets;  // filters whose objects are `def tgt` at first sight
  std::filesystem::path record;      // empty: no recording
  double record_interval = 1.0;      // s between recorded frames per filter
  double seconds = 0;                // 0: until stopped
  std::string host = "127.0.0.1";    // where our ports listen and what they register
  // The YARP release family of the peers (3.x or 4.0, whose float tags differ): what the bridge sends to MoBeE,
  // the grasper and its readers, and how it reads a peer until that peer's own bytes tell (yarp::VersionGuess).
  cgpip::yarp::YarpVersion yarp_version = cgpip::yarp::YarpVersion::v3;
  std::string left_port, right_port;  // default /<robot>/cam/left, /<robot>/cam/right
  std::string part = "right_arm";     // the arm whose hand grasps
  cgpip::yarp::Millis silence{1500};  // a stream silent this long is reconnected
  WorldModelOptions world;
  GraspOptions grasp;
  PairingOptions pairing;
  deploy::DeployOptions deploy;
  Log log;  // one line per event (the command adds the time stamp)
};

struct BridgeStats {
  std::uint64_t pairs = 0;       // stereo pairs processed
  std::uint64_t frames = 0;      // camera frames received
  std::uint64_t bad_frames = 0;  // malformed or undecodable messages, skipped
  std::uint64_t reconnects = 0;  // stream connections re-established
  std::uint64_t localised = 0;   // 3D positions sent to the world model
  double seconds = 0;            // since run() started
  double busy_seconds = 0;       // of that, processing pairs (filters, blobs, publishing, localising, RPC)
  double ms_per_pair() const { return pairs ? 1000 * busy_seconds / pairs : 0; }
  double pairs_per_second() const { return seconds > 0 ? pairs / seconds : 0; }
};

class Bridge {
 public:
  // Deploys every filter (a filter that fails to build or verify is refused: DeployError), loads the localiser,
  // opens and registers the ports and starts the readers. Throws when the name server cannot be found.
  explicit Bridge(BridgeOptions options);
  ~Bridge();
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  // Processes until `stop` (if given) becomes true, `quit` arrives on the control port, or options.seconds pass.
  // Then `opn`s a closed hand, removes its objects from the world model and stops reading.
  void run(const std::atomic<bool>* stop = nullptr);
  void request_stop() { quit_ = true; }

  BridgeStats stats() const;
  std::vector<std::string> filter_names() const;
  // The control port's commands, as the replier answers them (also for tests).
  cgpip::yarp::Bottle control(const cgpip::yarp::Bottle& request);

 private:
  struct Filter {
    std::string name;
    std::filesystem::path dir;
    deploy::Plugin plugin;
    std::unique_ptr<cgpip::yarp::Port> mask, position;
  };
  struct State {
    cgpip::yarp::Stamp stamp;
    std::vector<double> values;
  };
  class Reader;

  void log(const std::string& line) const {
    if (options_.log) options_.log(line);
  }
  std::unique_ptr<Filter> make_filter(const std::string& name, const std::filesystem::path& dir);
  std::string not_allowed(const std::filesystem::path& dir) const;
  void on_camera(bool left, const cgpip::yarp::Message& m, const std::string& port);
  void on_state(bool head, const cgpip::yarp::Message& m, cgpip::yarp::YarpVersion version, const std::string& port);
  std::optional<localise::Pose> pose_for(const cgpip::yarp::Stamp& stamp) const;
  void process(const StereoPair& pair);
  double now() const;
  void stop_readers();
  // Where the bridge's ports listen and which YARP release their Bottles follow.
  cgpip::yarp::Port::Options port_options() const;
  std::string pairing_report();
  // Without a stereo pair for this long (s), the bridge is not looking: objects are not forgotten meanwhile.
  static constexpr double kBlindAfter = 0.5;
  double last_pair_ = -1e300;

  BridgeOptions options_;
  cgpip::yarp::NameClient names_;
  std::unique_ptr<PositionEstimator> estimator_;
  RpcLink world_link_, hand_link_, grasper_link_;
  std::optional<Recorder> recorder_;

  mutable std::mutex mutex_;  // everything below: one processing cycle or one control request at a time
  std::map<std::string, std::unique_ptr<Filter>> filters_;
  std::set<std::string> adding_;  // names an `add` is deploying, outside the lock, reserved meanwhile
  WorldModel world_;
  Grasp grasp_;
  BridgeStats stats_;

  mutable std::mutex input_mutex_;  // what the readers hand over
  std::condition_variable input_cv_;
  StereoPairer pairer_;
  std::deque<State> head_, torso_;
  bool warned_no_state_ = false;

  std::atomic<std::uint64_t> frames_{0}, bad_frames_{0}, reconnects_{0};
  std::atomic<bool> quit_{false}, stopping_{false};
  std::int64_t start_ns_ = 0;
  std::unique_ptr<cgpip::yarp::Port> control_;
  // Runs what comes to the control port without asking for a reply (`yarp write`: 'D' messages).
  std::thread control_reader_;
  std::vector<std::unique_ptr<Reader>> readers_;
};

}  // namespace cgpip::robot_bridge
