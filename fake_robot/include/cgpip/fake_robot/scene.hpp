#pragma once
// The simulator's world: a wooden table in front of the robot with an orange ball that rolls along a known
// ellipse, a blue box and a green cylinder that stand still beside the path, and the head's slow looking-around.
// Everything is a function of time t (seconds since the simulator started), so the end-to-end test can compare
// what the bridge reports with the truth at any instant. Frames are ray-traced through the head model
// (localise::HeadModel), pixel by pixel, so the ground-truth mask is exact and agrees with HeadModel::project.
//
// Coordinates are the head model's root frame (waist origin, X forward, Y left, Z up, metres):
//   table top: z = table_z (0), x in [0.05, 0.85], y in [-0.55, 0.55]
//   ball (the object to find): radius 0.03, centre on the path
//     p(t) = (0.42 + 0.05 cos(2 pi t / 60), 0.12 sin(2 pi t / 60), table_z + 0.03)
//     i.e. a 10 x 24 cm ellipse, once a minute, counter-clockwise seen from above, at most 1.3 cm/s.
//   blue box:      0.05 m cube centred at (0.36, 0.24, table_z + 0.025)
//   green cylinder: radius 0.025, height 0.08, axis at (0.48, -0.24), standing on the table
// Head motion (pose_at): torso sways a few degrees around yaw 0, roll 0, pitch 20 (forward), the neck around
// pitch -20 (down), and the eyes track the ball with gain 0.8 plus a slow wobble, vergence set by its distance;
// every joint stays within the limits of localise::kJointLimits and the ball within both images.

#include <cstdint>
#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cgpip/localise/head_model.hpp"

namespace cgpip::fake_robot {

struct SceneOptions {
  double table_z = 0.0;
  double table_x0 = 0.05, table_x1 = 0.85, table_y0 = -0.55, table_y1 = 0.55;
  double ball_radius = 0.03;
  double path_centre_x = 0.42, path_centre_y = 0.0;
  double path_axis_x = 0.05, path_axis_y = 0.12;  // semi-axes
  double path_period = 60.0;                      // seconds per lap
  double noise_sigma = 2.0;                       // sensor noise, grey levels (0 = none)
};

class Scene {
 public:
  explicit Scene(localise::HeadModel model = localise::HeadModel(), SceneOptions options = {});
  const localise::HeadModel& model() const { return model_; }
  const SceneOptions& options() const { return options_; }

  // The ball's centre at time t.
  Eigen::Vector3d object_position(double t) const;
  // Distance from p to the nearest point of the path (the whole ellipse, at the ball's height).
  double path_distance(const Eigen::Vector3d& p) const;

  // The joints at time t, looking at the ball.
  localise::Pose pose_at(double t) const;
  // The same looking-around, but tracking a given point (the dataset writer moves the ball off the path).
  localise::Pose tracking_pose(double t, const Eigen::Vector3d& target) const;

  struct View {
    cv::Mat image;  // CV_8UC3 BGR, with noise
    cv::Mat mask;   // CV_8UC1, 255 where the ball is the nearest visible surface
  };
  // One eye's frame with the ball at `object`. `gain` scales the lighting (the dataset writer varies it).
  View render(const Eigen::Vector3d& object, const localise::Pose& pose, localise::Eye eye, std::uint64_t noise_seed,
              double gain = 1.0) const;
  // Only the mask, traced only where the ball can appear (fast enough for thousands of samples). Without
  // occluders it is the ball's whole outline, as if the box and cylinder were not there.
  cv::Mat object_mask(const Eigen::Vector3d& object, const localise::Pose& pose, localise::Eye eye,
                      bool occluders = true) const;
  // Whether the whole ball lies inside the eye's image, `margin` pixels from the border.
  bool ball_in_view(const Eigen::Vector3d& object, const localise::Pose& pose, localise::Eye eye,
                    double margin = 1) const;

 private:
  struct Hit;
  Hit trace(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, const Eigen::Vector3d& ball) const;
  bool shadowed(const Eigen::Vector3d& point, const Eigen::Vector3d& ball) const;
  cv::Rect ball_box(const Eigen::Vector3d& object, const localise::Pose& pose, localise::Eye eye) const;

  localise::HeadModel model_;
  SceneOptions options_;
};

// The centroid of a mask's non-zero pixels (cv::moments: pixel centres at integer coordinates), as a blob
// detector reports it; nullopt for an empty mask.
std::optional<Eigen::Vector2d> mask_centroid(const cv::Mat& mask);

}  // namespace cgpip::fake_robot
