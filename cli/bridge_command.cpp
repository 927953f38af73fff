// `cgpip bridge`: deployed filters on the robot's cameras, their blobs on icVision-style ports, localised in 3D,
// in MoBeE's world model, and the grasp reflex (cgpip::robot_bridge::Bridge), until SIGINT/SIGTERM, `quit` on
// /cgpip/bridge/rpc, or --seconds.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cgpip/robot_bridge/bridge.hpp"
#include "commands.hpp"
#include "event_log.hpp"
#include "stop_signal.hpp"
#include "yarp_options.hpp"

namespace cgpip {

namespace {

struct BridgeArgs {
  robot_bridge::BridgeOptions options;
  std::vector<std::string> filters;  // NAME=FILTER_DIR
  YarpArgs yarp;
  std::string localiser, calibration, record;
};

void run(BridgeArgs& args) {
  auto& o = args.options;
  for (const auto& f : args.filters) {
    const auto eq = f.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == f.size())
      throw UsageError("--filter: '" + f + "' is not NAME=FILTER_DIR");
    o.filters.emplace_back(f.substr(0, eq), f.substr(eq + 1));
  }
  o.yarp = name_server_of(args.yarp);
  o.yarp_version = version_of(args.yarp);
  for (const auto& t : o.targets) {
    bool known = false;
    for (const auto& [n, d] : o.filters) known = known || n == t;
    if (!known) throw UsageError("--target: '" + t + "' is not one of the --filter names");
  }
  o.localiser = args.localiser;
  o.calibration = args.calibration;
  o.record = args.record;
  o.log = [](const std::string& line) { log_event("cgpip bridge", line); };
  const auto& stop = stop_requested();
  robot_bridge::Bridge bridge(o);
  bridge.run(&stop);
}

}  // namespace

void add_bridge_command(CLI::App& app) {
  auto args = std::make_shared<BridgeArgs>();
  auto& o = args->options;
  auto* cmd = app.add_subcommand("bridge",
                                 "Run deployed filters on the robot's YARP cameras, publish their blobs, localise them "
                                 "and drive MoBeE's world model and the grasper");
  cmd->add_option("--filter", args->filters, "NAME=FILTER_DIR (an export); deployed and verified first")
      ->required()
      ->expected(1, -1);
  cmd->add_option("--allow-dir", o.allowed_dirs,
                  "A folder the control port's `add NAME DIR` may deploy filters from (with its subfolders); "
                  "repeatable. Without it, `add` is refused: it compiles and loads code")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--pair-tolerance", o.pairing.time_tolerance,
                  "Seconds within which a left and a right frame with their own counters are of one instant; 0 = half "
                  "the frame period measured on the streams")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--robot", o.robot, "Robot name in the port names (/<robot>/cam/left ...)")->capture_default_str();
  add_yarp_options(*cmd, args->yarp, "default: from yarp.conf");
  auto* loc = cmd->add_option("--localiser", args->localiser, "Learned localiser model (JSON, cgpip localise train)")
                  ->check(CLI::ExistingFile);
  cmd->add_option("--calibration", args->calibration, "Head model calibration (JSON) for stereo triangulation")
      ->check(CLI::ExistingFile)
      ->excludes(loc);
  cmd->add_option("--min-area", o.min_area, "Smallest blob, in pixels")
      ->capture_default_str()
      ->check(CLI::Range(1, 1 << 24));
  cmd->add_option("--target", o.targets,
                  "Filter NAME whose object is a target (def tgt at first sight); others are obstacles");
  cmd->add_option("--record", args->record,
                  "Save frames with the current masks as a dataset folder (DIR/<NAME>/images, masks)");
  cmd->add_option("--record-interval", o.record_interval, "Seconds between recorded frames per filter")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--grasp-distance", o.grasp.distance, "Close the hand within this distance of the target, m")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--forget-after", o.world.forget_after, "Remove an object from MoBeE after this long unseen, s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--host", o.host, "Address our ports listen on and register")->capture_default_str();
  cmd->add_option("--seconds", o.seconds, "Stop after this long (0 = until SIGINT/SIGTERM or quit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
