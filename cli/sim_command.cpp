// `cgpip sim`: the simulated iCub (cgpip::fake_robot::Simulator) until SIGINT/SIGTERM or --seconds, or one of the
// ground-truth writers (--write-samples, --write-dataset, --write-calibration), which write and exit.

#include <chrono>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "cgpip/fake_robot/simulator.hpp"
#include "cgpip/fake_robot/writers.hpp"
#include "cgpip/localise/head_model.hpp"
#include "commands.hpp"
#include "event_log.hpp"
#include "stop_signal.hpp"
#include "yarp_options.hpp"

namespace cgpip {

namespace {

struct SimArgs {
  fake_robot::SimOptions options;
  std::string calibration;  // load the head model from here instead of the defaults
  double seconds = 0;
  double noise = 2.0;
  std::string yarp_conf, log;
  YarpArgs yarp;
  double camera_skew_ms = 0;
  std::string write_samples, write_dataset, write_calibration;
  std::size_t samples = 1000, train = 12, validation = 8;
  std::string sample_poses = "operating";
};

std::string num(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

void run(SimArgs& args) {
  auto log = [](const std::string& line) { log_event("cgpip sim", line); };
  if (!args.calibration.empty()) args.options.calibration = localise::load_calibration(args.calibration);
  args.options.scene.noise_sigma = args.noise;
  const bool writing = !args.write_samples.empty() || !args.write_dataset.empty() || !args.write_calibration.empty();
  if (writing) {
    const fake_robot::Scene scene(localise::HeadModel(args.options.calibration), args.options.scene);
    if (!args.write_calibration.empty()) {
      localise::save_calibration(args.write_calibration, args.options.calibration);
      std::cout << "wrote the head model's calibration to " << args.write_calibration << "\n";
    }
    if (!args.write_samples.empty()) {
      fake_robot::SampleOptions o;
      o.count = args.samples;
      o.seed = args.options.seed;
      o.poses = fake_robot::parse_sample_poses(args.sample_poses);
      const std::size_t tried = fake_robot::write_samples(scene, args.write_samples, o);
      std::cout << "wrote " << args.samples << " localisation samples to " << args.write_samples << " (" << tried
                << " poses tried; the others did not show the whole ball to both eyes)\n";
    }
    if (!args.write_dataset.empty()) {
      const std::size_t n =
          fake_robot::write_dataset(scene, args.write_dataset, {args.train, args.validation, args.options.seed});
      std::cout << "wrote " << n << " frames (" << args.train << " training, " << args.validation << " validation) to "
                << args.write_dataset << "\n";
    }
    return;
  }
  const auto& stop = stop_requested();
  args.options.yarp_conf_dir = args.yarp_conf;
  args.options.external_name_server = name_server_of(args.yarp);
  args.options.yarp_version = version_of(args.yarp);
  args.options.camera_skew = args.camera_skew_ms / 1000;
  args.options.log = args.log;
  args.options.on_event = log;
  fake_robot::Simulator simulator(args.options);
  simulator.start();
  const auto& sc = simulator.scene().options();
  log("robot /" + args.options.robot + "; the ball (radius " + num(sc.ball_radius) +
      " m) circles an ellipse centred at (" + num(sc.path_centre_x) + ", " + num(sc.path_centre_y) +
      ") with semi-axes " + num(sc.path_axis_x) + " x " + num(sc.path_axis_y) + " m every " + num(sc.path_period) +
      " s" + (args.log.empty() ? "" : "; logging requests to " + args.log));
  const auto begin = std::chrono::steady_clock::now();
  while (!stop) {
    if (args.seconds > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count() >= args.seconds)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  simulator.stop();
}

}  // namespace

void add_sim_command(CLI::App& app) {
  auto args = std::make_shared<SimArgs>();
  auto* cmd = app.add_subcommand(
      "sim",
      "Simulate the iCub on loopback over YARP: name server, stereo cameras on a table scene, head and torso "
      "state, MoBeE world and arm, LEOGrasper; or write its ground truth");
  auto& o = args->options;
  cmd->add_option("--robot", o.robot, "Robot name in the port names (/<robot>/cam/left ...)")->capture_default_str();
  auto* own_port =
      cmd->add_option("--yarp-port", o.yarp_port, "Port of the simulator's name server (0 = any free port)")
          ->capture_default_str()
          ->check(CLI::Range(0, 65535));
  add_yarp_options(*cmd, args->yarp,
                   "an external name server, e.g. a real yarpserver, to register with instead of running one");
  cmd->get_option("--yarp")->excludes(own_port);
  cmd->add_option("--host", o.host, "Address every port listens on and registers")->capture_default_str();
  cmd->add_option("--yarp-conf", args->yarp_conf,
                  "Write DIR/yarp.conf naming the name server (e.g. for YARP_CONFIG_HOME)");
  cmd->add_option("--log", args->log, "Append every RPC request, its reply and the true object position as JSON lines");
  cmd->add_option("--fps", o.fps, "Camera frames (and joint states) per second")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 100.0));
  cmd->add_option("--camera-skew", args->camera_skew_ms,
                  "Milliseconds (under a frame period): the right camera becomes a grabber of its own, with its own "
                  "frame counter, taking each frame later than the left by an offset that drifts from 0 to this and "
                  "back every 10 s, as two free-running cameras do; 0 = one grabber for both eyes")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seconds", args->seconds, "Stop after this long (0 = until SIGINT/SIGTERM)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", o.seed, "Seed of the sensor noise and of the writers")->capture_default_str();
  cmd->add_option("--noise", args->noise, "Sensor noise, standard deviation in grey levels")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 50.0));
  cmd->add_option("--hand-speed", o.hand_speed, "Speed of the simulated hand toward the target, m/s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--calibration", args->calibration,
                  "Head model calibration (JSON) to simulate instead of the default")
      ->check(CLI::ExistingFile);
  cmd->add_option("--write-samples", args->write_samples, "Write localisation training samples (CSV) and exit");
  cmd->add_option("--samples", args->samples, "How many samples --write-samples writes")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{10000000}));
  cmd->add_option("--sample-poses", args->sample_poses,
                  "How --write-samples poses the head and places the ball. operating: as the thesis collected "
                  "samples on the robot, in the regime the localiser then works in: the sim's own head motion "
                  "(torso pitch ~20, neck pitch ~-20, swaying) at random instants, the eyes tracking the ball, the "
                  "ball on the table around its path or up to 5 cm above. random: any pose within the joint limits, "
                  "the ball anywhere 0.2-0.6 m in front, up to 25 cm above the table (covers every pose; a 10-unit "
                  "net trained on it is ~2 cm off in the operating regime)")
      ->capture_default_str()
      ->check(CLI::IsMember({"operating", "random"}));
  cmd->add_option("--write-dataset", args->write_dataset,
                  "Write a dataset folder of rendered frames and exact masks and exit");
  cmd->add_option("--train", args->train, "Training frames for --write-dataset")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000}));
  cmd->add_option("--validation", args->validation, "Validation frames for --write-dataset")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{0}, std::size_t{100000}));
  cmd->add_option("--write-calibration", args->write_calibration, "Write the head model's calibration (JSON) and exit");
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
