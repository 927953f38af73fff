#pragma once
// Ground truth from the simulator, for training what the bridge runs:
//   - localisation samples (thesis 3.5), collected one of two ways (SampleOptions::poses):
//       operating (the default): as the thesis collected them on the robot, in the regime the localiser is then
//         used in. The head and torso follow the simulator's own looking-around (Scene::tracking_pose at a random
//         time t: torso sway around pitch 20, neck around pitch -20, the eyes tracking the ball with their gain,
//         wobble and vergence), and the ball lies on the table around its path or a little above it. A
//         localiser trained on these is accurate where `cgpip bridge` follows the sim's ball: with 2500 samples
//         its test MAE is ~2 mm per axis and the bridge's `set` positions are ~4 mm from the truth, where one
//         trained on 2500 `random` samples (test MAE ~9 mm per axis) is ~20 mm off there, max = mean: ten
//         hidden units spread over the whole joint range give a smooth fit whose error varies slowly, so over
//         the small operating region it is an offset rather than noise.
//       random: ball positions anywhere in a wider workspace, on and above the table, seen from random head and
//         torso poses over the whole of localise::kJointLimits. Covers every pose, accurate in none.
//     A sample is kept only when the whole ball
//     lies inside both images and nothing hides any of it (a cut or hidden blob would move its centroid).
//     The pixel positions are the centroids of the rendered masks (what the bridge's blob detector reports),
//     not the projected centre. CSV with exactly the header
//       xL,yL,xR,yR,neck0,neck1,neck2,eye0,eye1,eye2,torso0,torso1,torso2,X,Y,Z
//     (pixels, degrees, metres; joints in state-port order, position = the ball's centre in the root frame).
//   - a cgpip dataset folder (images/, masks/, validation/images, validation/masks; PNG, names sim_NNN.png)
//     of rendered camera frames with exact masks of the ball, so `cgpip train DIR` evolves its detector.
//     The ball is placed anywhere on the table around its path, the head tracks it as it does while
//     streaming (with extra jitter), the eye and the lighting gain vary.
// Both depend only on the scene and the seed.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cgpip/fake_robot/scene.hpp"

namespace cgpip::fake_robot {

inline constexpr const char* kSamplesHeader = "xL,yL,xR,yR,neck0,neck1,neck2,eye0,eye1,eye2,torso0,torso1,torso2,X,Y,Z";

struct LocalisationSample {
  Eigen::Vector2d left = Eigen::Vector2d::Zero(), right = Eigen::Vector2d::Zero();  // mask centroids, pixels
  localise::Pose pose;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // the ball's centre
};

// The sample for one ball position and pose, or nullopt when the ball is not wholly and freely visible in
// both eyes.
std::optional<LocalisationSample> make_sample(const Scene& scene, const Eigen::Vector3d& position,
                                              const localise::Pose& pose);

enum class SamplePoses { operating, random };

// The box the ball's centre is drawn from (root frame); z is above the table top, from resting on it upward.
struct SampleWorkspace {
  double x0 = 0.20, x1 = 0.60, y0 = -0.30, y1 = 0.30, z_above = 0.25;
};
// The workspace of `random` samples: the table in front of the robot, up to 25 cm above it.
inline constexpr SampleWorkspace kRandomWorkspace{};
// The workspace of `operating` samples: the ball's path (its ellipse) plus `margin` on every side, from resting
// on the table to `z_above` above it.
SampleWorkspace operating_workspace(const Scene& scene, double margin = 0.06, double z_above = 0.05);

struct SampleOptions {
  std::size_t count = 1000;
  std::uint64_t seed = 1;
  SamplePoses poses = SamplePoses::operating;
  std::optional<SampleWorkspace> workspace;    // none: the mode's own (operating_workspace or kRandomWorkspace)
  double time_span = 3600;                     // operating: the head's looking-around is taken at t in [0, span)
  std::size_t max_attempts_per_sample = 2000;  // a workspace nobody can see fails instead of looping forever
};

// Parses "operating" or "random"; throws std::invalid_argument otherwise.
SamplePoses parse_sample_poses(const std::string& text);

// The samples write_samples writes, in memory (for training in-process).
std::vector<LocalisationSample> make_samples(const Scene& scene, const SampleOptions& options = {},
                                             std::size_t* attempts = nullptr);

// Writes the CSV; returns how many poses were tried for `count` samples. Throws std::runtime_error when the
// file cannot be written or samples cannot be found.
std::size_t write_samples(const Scene& scene, const std::filesystem::path& file, const SampleOptions& options = {});

struct DatasetOptions {
  std::size_t train = 12;
  std::size_t validation = 8;
  std::uint64_t seed = 1;
};

// Writes the dataset folder (old sim_*.png files in its four folders are removed first) and README.txt;
// returns the number of frames written. Throws std::invalid_argument for train == 0.
std::size_t write_dataset(const Scene& scene, const std::filesystem::path& dir, const DatasetOptions& options = {});

}  // namespace cgpip::fake_robot
