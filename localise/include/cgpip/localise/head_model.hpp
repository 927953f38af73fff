#pragma once
// A simplified, documented kinematic model of the iCub's torso, neck and eyes, with one pinhole camera per
// eye. `cgpip sim` renders through it, and the bridge's geometric localiser triangulates through it (from a
// calibration file), so both sides agree on every convention written here.
//
// Root frame: origin at the waist (the torso's pitch axis), X forward, Y to the robot's left, Z up; metres.
// A table in front of the robot therefore has X > 0, and the right hand works at Y < 0.
//
// Joints, in degrees, in the order of the iCub's state ports (Pose::head = /<robot>/head/state:o,
// Pose::torso = /<robot>/torso/state:o) and of the localiser's CSV columns:
//   head[0] neck pitch   + looks up            head[3] eye tilt      + looks up
//   head[1] neck roll    + tilts to the right  head[4] eye version   + looks left
//   head[2] neck yaw     + turns left          head[5] eye vergence  + converges (0 = parallel eyes)
//   torso[0] yaw         + turns left          torso[1] roll + leans right   torso[2] pitch + leans forward
// The iCub's torso board lists yaw, roll, pitch, but the chain from the waist is pitch, roll, yaw; this model
// follows the chain. Every rotation is right-handed about an axis of the frame before it:
//   root -> torso   Ry(+pitch) Rx(+roll) Rz(+yaw)
//   torso -> neck   T(0, 0, neck_height) Ry(-neck pitch) Rx(+neck roll) Rz(+neck yaw)
//   neck -> eyes    T(eye_forward, 0, eye_height) Ry(-tilt)            (the cyclopean point between the eyes)
//   eyes -> left    T(0, +baseline/2, 0) Rz(version - vergence/2)
//   eyes -> right   T(0, -baseline/2, 0) Rz(version + vergence/2)     (so vergence > 0 turns both inwards)
//   eye -> camera   optical frame: z along the eye's X (the line of sight), x = -Y (image right), y = -Z (down)
// Pinhole, no distortion: u = fx x/z + cx, v = fy y/z + cy. Pixel (i, j) is the centre of column i, row j, as
// cv::moments counts it, so the image centre of a 320x240 camera is (159.5, 119.5).

#include <array>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace cgpip::localise {

enum class Eye { left, right };
const char* eye_name(Eye e);

struct Intrinsics {
  int width = 320;
  int height = 240;
  double fx = 257.0, fy = 257.0;
  double cx = 159.5, cy = 119.5;
  friend bool operator==(const Intrinsics&, const Intrinsics&) = default;
};

struct HeadGeometry {
  double neck_height = 0.30;  // waist -> neck base, along the torso's Z
  double eye_forward = 0.06;  // neck -> cyclopean eye point, along the neck's X
  double eye_height = 0.10;   // ... and along the neck's Z
  double baseline = 0.068;    // between the two eyes' optical centres
  friend bool operator==(const HeadGeometry&, const HeadGeometry&) = default;
};

// What a calibration file holds: both eyes share the intrinsics.
struct Calibration {
  Intrinsics intrinsics;
  HeadGeometry geometry;
  friend bool operator==(const Calibration&, const Calibration&) = default;
};

// A malformed calibration file; the message names the file and the field.
class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// JSON: {"model": "...", "intrinsics": {width, height, fx, fy, cx, cy}, "geometry": {neck_height, eye_forward,
// eye_height, baseline}, plus a "conventions" string for humans. Unknown fields are ignored.
std::string calibration_to_json(const Calibration& c);
Calibration calibration_from_json(const std::string& text, const std::string& source = "calibration");
void save_calibration(const std::filesystem::path& file, const Calibration& c);
Calibration load_calibration(const std::filesystem::path& file);

// Degrees, in state-port order (see above).
struct Pose {
  std::array<double, 6> head{};
  std::array<double, 3> torso{};
  friend bool operator==(const Pose&, const Pose&) = default;
};

// The iCub joint limits of thesis table 3.3 (degrees), in CSV order neck0..2, eye0..2, torso0..2: what the
// simulator samples poses from and what the learned localiser scales its inputs by.
struct JointRange {
  double min, max;
};
inline constexpr std::array<JointRange, 9> kJointLimits{{{-25, 25},
                                                         {-25, 25},
                                                         {-10, 10},  // neck pitch, roll, yaw
                                                         {-20, 20},
                                                         {-15, 15},
                                                         {0, 5},  // eye tilt, version, vergence
                                                         {-20, 20},
                                                         {-20, 20},
                                                         {0, 50}}};  // torso yaw, roll, pitch
std::array<double, 9> joint_vector(const Pose& p);                   // neck0..2, eye0..2, torso0..2
Pose pose_from_vector(const std::array<double, 9>& v);

struct Ray {
  Eigen::Vector3d origin;     // root frame
  Eigen::Vector3d direction;  // unit
};

struct Triangulation {
  Eigen::Vector3d point;  // the midpoint of the two rays' common perpendicular (least squares for two lines)
  double gap = 0;         // length of that perpendicular: how far the two rays miss each other (m)
  double depth_left = 0, depth_right = 0;  // distances along each ray to its closest point
};

class HeadModel {
 public:
  explicit HeadModel(Calibration c = {});
  const Calibration& calibration() const { return calibration_; }
  const Intrinsics& intrinsics() const { return calibration_.intrinsics; }

  // Camera -> root: the camera's optical frame in root coordinates.
  Eigen::Isometry3d camera_pose(const Pose& pose, Eye eye) const;
  // The cyclopean point's frame (after the eye tilt, before version/vergence) in root coordinates.
  Eigen::Isometry3d eyes_pose(const Pose& pose) const;

  // Where a root-frame point appears in one eye; nullopt when it is not in front of the camera. The pixel
  // may lie outside the image.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& point, const Pose& pose, Eye eye) const;
  bool in_image(const Eigen::Vector2d& pixel, double margin = 0) const;
  // The line of sight through a pixel.
  Ray ray(const Eigen::Vector2d& pixel, const Pose& pose, Eye eye) const;
  // The 3D point seen at pixel_left and pixel_right; nullopt when the rays are (nearly) parallel or the point
  // would lie behind either camera.
  std::optional<Triangulation> triangulate(const Eigen::Vector2d& pixel_left, const Eigen::Vector2d& pixel_right,
                                           const Pose& pose) const;

 private:
  Calibration calibration_;
};

}  // namespace cgpip::localise
