#include "cgpip/localise/head_model.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cgpip/json_input/bounded_json.hpp"

namespace cgpip::localise {

namespace {
constexpr double kDeg = M_PI / 180.0;

Eigen::Matrix3d rx(double deg) { return Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d ry(double deg) { return Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d rz(double deg) { return Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

Eigen::Isometry3d transform(const Eigen::Vector3d& t, const Eigen::Matrix3d& r) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.translation() = t;
  x.linear() = r;
  return x;
}

// Eye frame (X line of sight, Y left, Z up) -> optical frame (z line of sight, x right, y down): the columns
// are the optical axes in eye coordinates.
Eigen::Matrix3d optical_from_eye() {
  Eigen::Matrix3d m;
  m.col(0) = Eigen::Vector3d(0, -1, 0);
  m.col(1) = Eigen::Vector3d(0, 0, -1);
  m.col(2) = Eigen::Vector3d(1, 0, 0);
  return m;
}

constexpr const char* kConventions =
    "root frame at the waist: X forward, Y left, Z up, metres; joints in degrees in state-port order "
    "(head: neck pitch +up, neck roll +right, neck yaw +left, eye tilt +up, version +left, vergence +inwards; "
    "torso: yaw +left, roll +right, pitch +forward); chain Ry(pitch)Rx(roll)Rz(yaw) T(0,0,neck_height) "
    "Ry(-neck pitch)Rx(neck roll)Rz(neck yaw) T(eye_forward,0,eye_height) Ry(-tilt), eyes at +-baseline/2 along Y "
    "panned by version -+ vergence/2; pinhole u = fx x/z + cx with pixel centres at integers";

// Field access that names what is wrong.
double number_field(const nlohmann::json& group, const std::string& group_name, const char* key,
                    const std::string& source, bool positive) {
  const std::string where = source + ": " + group_name + "." + key;
  if (!group.contains(key)) throw CalibrationError(where + ": missing");
  const auto& v = group.at(key);
  if (!v.is_number()) throw CalibrationError(where + ": must be a number, not " + shown(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw CalibrationError(where + ": must be finite");
  if (positive && !(x > 0)) throw CalibrationError(where + ": must be positive, not " + shown(v));
  return x;
}

const nlohmann::json& group_field(const nlohmann::json& j, const char* key, const std::string& source) {
  if (!j.contains(key)) throw CalibrationError(source + ": " + key + ": missing");
  if (!j.at(key).is_object()) throw CalibrationError(source + ": " + key + ": must be an object");
  return j.at(key);
}
}  // namespace

const char* eye_name(Eye e) { return e == Eye::left ? "left" : "right"; }

std::string calibration_to_json(const Calibration& c) {
  nlohmann::json j;
  j["model"] = "cgpip simplified iCub head (pinhole stereo)";
  j["conventions"] = kConventions;
  const Intrinsics& i = c.intrinsics;
  j["intrinsics"] = {{"width", i.width}, {"height", i.height}, {"fx", i.fx}, {"fy", i.fy}, {"cx", i.cx}, {"cy", i.cy}};
  const HeadGeometry& g = c.geometry;
  j["geometry"] = {{"neck_height", g.neck_height},
                   {"eye_forward", g.eye_forward},
                   {"eye_height", g.eye_height},
                   {"baseline", g.baseline}};
  return j.dump(2) + "\n";
}

Calibration calibration_from_json(const std::string& text, const std::string& source) {
  nlohmann::json j;
  try {
    j = parse_bounded_json(text);
  } catch (const JsonInputError& e) {
    throw CalibrationError(source + ": not JSON: " + e.what());
  }
  if (!j.is_object()) throw CalibrationError(source + ": must be a JSON object");
  Calibration c;
  const auto& in = group_field(j, "intrinsics", source);
  const double w = number_field(in, "intrinsics", "width", source, true);
  const double h = number_field(in, "intrinsics", "height", source, true);
  if (w != std::floor(w) || w > 16384)
    throw CalibrationError(source + ": intrinsics.width: must be a whole number of pixels");
  if (h != std::floor(h) || h > 16384)
    throw CalibrationError(source + ": intrinsics.height: must be a whole number of pixels");
  c.intrinsics.width = static_cast<int>(w);
  c.intrinsics.height = static_cast<int>(h);
  c.intrinsics.fx = number_field(in, "intrinsics", "fx", source, true);
  c.intrinsics.fy = number_field(in, "intrinsics", "fy", source, true);
  c.intrinsics.cx = number_field(in, "intrinsics", "cx", source, false);
  c.intrinsics.cy = number_field(in, "intrinsics", "cy", source, false);
  const auto& g = group_field(j, "geometry", source);
  c.geometry.neck_height = number_field(g, "geometry", "neck_height", source, false);
  c.geometry.eye_forward = number_field(g, "geometry", "eye_forward", source, false);
  c.geometry.eye_height = number_field(g, "geometry", "eye_height", source, false);
  c.geometry.baseline = number_field(g, "geometry", "baseline", source, true);
  return c;
}

void save_calibration(const std::filesystem::path& file, const Calibration& c) {
  std::ofstream out(file);
  out << calibration_to_json(c);
  if (!out) throw CalibrationError(file.string() + ": cannot write");
}

Calibration load_calibration(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw CalibrationError(file.string() + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return calibration_from_json(ss.str(), file.string());
}

std::array<double, 9> joint_vector(const Pose& p) {
  return {p.head[0], p.head[1], p.head[2], p.head[3], p.head[4], p.head[5], p.torso[0], p.torso[1], p.torso[2]};
}

Pose pose_from_vector(const std::array<double, 9>& v) {
  Pose p;
  for (int i = 0; i < 6; ++i) p.head[i] = v[i];
  for (int i = 0; i < 3; ++i) p.torso[i] = v[6 + i];
  return p;
}

HeadModel::HeadModel(Calibration c) : calibration_(c) {}

Eigen::Isometry3d HeadModel::eyes_pose(const Pose& p) const {
  const HeadGeometry& g = calibration_.geometry;
  const Eigen::Isometry3d torso = transform(Eigen::Vector3d::Zero(), ry(p.torso[2]) * rx(p.torso[1]) * rz(p.torso[0]));
  const Eigen::Isometry3d neck =
      transform(Eigen::Vector3d(0, 0, g.neck_height), ry(-p.head[0]) * rx(p.head[1]) * rz(p.head[2]));
  const Eigen::Isometry3d eyes = transform(Eigen::Vector3d(g.eye_forward, 0, g.eye_height), ry(-p.head[3]));
  return torso * neck * eyes;
}

Eigen::Isometry3d HeadModel::camera_pose(const Pose& p, Eye eye) const {
  const double half = calibration_.geometry.baseline / 2;
  const double version = p.head[4], vergence = p.head[5];
  const Eigen::Isometry3d eye_frame = eye == Eye::left
                                          ? transform(Eigen::Vector3d(0, half, 0), rz(version - vergence / 2))
                                          : transform(Eigen::Vector3d(0, -half, 0), rz(version + vergence / 2));
  return eyes_pose(p) * eye_frame * transform(Eigen::Vector3d::Zero(), optical_from_eye());
}

std::optional<Eigen::Vector2d> HeadModel::project(const Eigen::Vector3d& point, const Pose& p, Eye eye) const {
  const Eigen::Vector3d c = camera_pose(p, eye).inverse() * point;
  if (c.z() <= 1e-9) return std::nullopt;
  const Intrinsics& in = calibration_.intrinsics;
  return Eigen::Vector2d(in.fx * c.x() / c.z() + in.cx, in.fy * c.y() / c.z() + in.cy);
}

bool HeadModel::in_image(const Eigen::Vector2d& px, double margin) const {
  const Intrinsics& in = calibration_.intrinsics;
  // Pixel centres run from 0 to size-1; a pixel's area reaches half a pixel further.
  return px.x() >= -0.5 + margin && px.y() >= -0.5 + margin && px.x() <= in.width - 0.5 - margin &&
         px.y() <= in.height - 0.5 - margin;
}

Ray HeadModel::ray(const Eigen::Vector2d& px, const Pose& p, Eye eye) const {
  const Intrinsics& in = calibration_.intrinsics;
  const Eigen::Isometry3d cam = camera_pose(p, eye);
  const Eigen::Vector3d d((px.x() - in.cx) / in.fx, (px.y() - in.cy) / in.fy, 1.0);
  return {cam.translation(), (cam.linear() * d).normalized()};
}

std::optional<Triangulation> HeadModel::triangulate(const Eigen::Vector2d& pixel_left,
                                                    const Eigen::Vector2d& pixel_right, const Pose& p) const {
  const Ray l = ray(pixel_left, p, Eye::left), r = ray(pixel_right, p, Eye::right);
  // Closest points o_l + s d_l and o_r + t d_r: the normal equations of min |o_l + s d_l - o_r - t d_r|^2.
  const Eigen::Vector3d w = l.origin - r.origin;
  const double b = l.direction.dot(r.direction), d = l.direction.dot(w), e = r.direction.dot(w);
  const double denom = 1 - b * b;
  if (denom < 1e-12) return std::nullopt;  // parallel lines of sight: no depth
  const double s = (b * e - d) / denom, t = (e - b * d) / denom;
  if (s <= 0 || t <= 0) return std::nullopt;
  const Eigen::Vector3d pl = l.origin + s * l.direction, pr = r.origin + t * r.direction;
  return Triangulation{(pl + pr) / 2, (pl - pr).norm(), s, t};
}

}  // namespace cgpip::localise
