#include "cgpip/fake_robot/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace cgpip::fake_robot {

using Eigen::Vector2d;
using Eigen::Vector3d;
using localise::Eye;
using localise::Pose;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2 * M_PI;

// The static distractors (see scene.hpp).
const Vector3d kBoxMin(0.335, 0.215, 0.0), kBoxMax(0.385, 0.265, 0.05);  // z relative to the table
constexpr double kCylX = 0.48, kCylY = -0.24, kCylR = 0.025, kCylH = 0.08;

// BGR colours, 0..255.
const Vector3d kBall(30, 120, 240), kBox(190, 90, 35), kCyl(60, 165, 55), kFloor(80, 85, 90), kWall(205, 200, 195),
    kWood(115, 142, 165);  // a pale, greyish oak: clearly less saturated than the ball
const Vector3d kToLight = Vector3d(-0.25, 0.35, 1.0).normalized();  // from above, a little behind and left

double sphere_hit(const Vector3d& o, const Vector3d& d, const Vector3d& c, double r) {
  const Vector3d oc = o - c;
  const double b = oc.dot(d), cc = oc.squaredNorm() - r * r, disc = b * b - cc;
  if (disc < 0) return kInf;
  const double s = std::sqrt(disc);
  const double t = -b - s;
  if (t > 1e-9) return t;
  return -b + s > 1e-9 ? -b + s : kInf;
}

// Slab test; `normal` gets the face normal.
double box_hit(const Vector3d& o, const Vector3d& d, const Vector3d& lo, const Vector3d& hi, Vector3d* normal) {
  double t0 = -kInf, t1 = kInf;
  int axis = -1;
  double sign = 0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (o[i] < lo[i] || o[i] > hi[i]) return kInf;
      continue;
    }
    double a = (lo[i] - o[i]) / d[i], b = (hi[i] - o[i]) / d[i];
    double s = -1;
    if (a > b) {
      std::swap(a, b);
      s = 1;
    }
    if (a > t0) {
      t0 = a;
      axis = i;
      sign = s;
    }
    t1 = std::min(t1, b);
  }
  if (t0 > t1 || t0 <= 1e-9 || axis < 0) return kInf;
  if (normal) {
    *normal = Vector3d::Zero();
    (*normal)[axis] = sign;
  }
  return t0;
}

// A vertical cylinder standing on z0 with its top cap.
double cylinder_hit(const Vector3d& o, const Vector3d& d, double z0, Vector3d* normal) {
  double best = kInf;
  const double ox = o.x() - kCylX, oy = o.y() - kCylY;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-12) {
    const double b = ox * d.x() + oy * d.y(), c = ox * ox + oy * oy - kCylR * kCylR, disc = b * b - a * c;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / a;
      const double z = o.z() + t * d.z();
      if (t > 1e-9 && z >= z0 && z <= z0 + kCylH) {
        best = t;
        if (normal) *normal = Vector3d(ox + t * d.x(), oy + t * d.y(), 0).normalized();
      }
    }
  }
  if (std::abs(d.z()) > 1e-12) {
    const double t = (z0 + kCylH - o.z()) / d.z();
    const double x = ox + t * d.x(), y = oy + t * d.y();
    if (t > 1e-9 && t < best && x * x + y * y <= kCylR * kCylR) {
      best = t;
      if (normal) *normal = Vector3d::UnitZ();
    }
  }
  return best;
}

// Cheap deterministic value noise for the wood grain (no state, so rendering is reproducible and thread-safe).
double hash01(int x, int y) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 374761393u + static_cast<std::uint32_t>(y) * 668265263u;
  h = (h ^ (h >> 13)) * 1274126177u;
  return ((h ^ (h >> 16)) & 0xffffff) / double(0xffffff);
}
double value_noise(double x, double y) {
  const int xi = static_cast<int>(std::floor(x)), yi = static_cast<int>(std::floor(y));
  const double fx = x - xi, fy = y - yi;
  const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  const double a = hash01(xi, yi), b = hash01(xi + 1, yi), c = hash01(xi, yi + 1), e = hash01(xi + 1, yi + 1);
  return (a + (b - a) * sx) + ((c + (e - c) * sx) - (a + (b - a) * sx)) * sy;
}

Vector3d wood(double x, double y) {
  const double grain =
      0.5 + 0.5 * std::sin(kTwoPi * (x * 9 + 1.2 * value_noise(x * 6, y * 25) + 0.15 * std::sin(y * 40)));
  const double blotch = value_noise(x * 30, y * 4);
  return kWood * (0.86 + 0.14 * grain + 0.10 * (blotch - 0.5));
}

double clamp_to(double v, const localise::JointRange& r) { return std::clamp(v, r.min, r.max); }
}  // namespace

struct Scene::Hit {
  enum Kind { none, ball, box, cylinder, table, floor, wall } kind = none;
  double t = kInf;
  Vector3d normal = Vector3d::UnitZ();
};

Scene::Scene(localise::HeadModel model, SceneOptions options) : model_(std::move(model)), options_(options) {}

Vector3d Scene::object_position(double t) const {
  const double a = kTwoPi * t / options_.path_period;
  return {options_.path_centre_x + options_.path_axis_x * std::cos(a),
          options_.path_centre_y + options_.path_axis_y * std::sin(a), options_.table_z + options_.ball_radius};
}

double Scene::path_distance(const Vector3d& p) const {
  // Dense sampling is plenty: 3600 points on a 0.5 m ellipse are 0.15 mm apart.
  double best = kInf;
  for (int i = 0; i < 3600; ++i) best = std::min(best, (object_position(options_.path_period * i / 3600.0) - p).norm());
  return best;
}

Pose Scene::tracking_pose(double t, const Vector3d& target) const {
  const auto& lim = localise::kJointLimits;
  Pose p;
  p.torso = {clamp_to(3 * std::sin(kTwoPi * t / 47), lim[6]), clamp_to(2 * std::sin(kTwoPi * t / 61), lim[7]),
             clamp_to(20 + 3 * std::sin(kTwoPi * t / 53), lim[8])};
  p.head[0] = clamp_to(-20 + 3 * std::sin(kTwoPi * t / 29), lim[0]);
  p.head[1] = clamp_to(2 * std::sin(kTwoPi * t / 37), lim[1]);
  p.head[2] = clamp_to(4 * std::sin(kTwoPi * t / 41), lim[2]);
  // The eyes: tilt to the target's elevation, then pan to its azimuth in the tilted frame, each with gain 0.8
  // and a wobble, so the ball wanders around the image instead of sitting at its centre.
  Pose level = p;
  level.head[3] = level.head[4] = level.head[5] = 0;
  Vector3d local = model_.eyes_pose(level).inverse() * target;
  const double elevation = std::atan2(local.z(), std::hypot(local.x(), local.y())) * 180 / M_PI;
  p.head[3] = clamp_to(0.8 * elevation + 2 * std::sin(kTwoPi * t / 23), lim[3]);
  Pose tilted = level;
  tilted.head[3] = p.head[3];
  local = model_.eyes_pose(tilted).inverse() * target;
  const double azimuth = std::atan2(local.y(), local.x()) * 180 / M_PI;
  p.head[4] = clamp_to(0.8 * azimuth + 2 * std::sin(kTwoPi * t / 17), lim[4]);
  const double vergence = 2 * std::atan(model_.calibration().geometry.baseline / 2 / local.norm()) * 180 / M_PI;
  p.head[5] = clamp_to(0.9 * vergence, lim[5]);
  return p;
}

Pose Scene::pose_at(double t) const { return tracking_pose(t, object_position(t)); }

Scene::Hit Scene::trace(const Vector3d& o, const Vector3d& d, const Vector3d& ball) const {
  Hit h;
  const double z0 = options_.table_z;
  if (double t = sphere_hit(o, d, ball, options_.ball_radius); t < h.t) {
    h = {Hit::ball, t, (o + t * d - ball).normalized()};
  }
  Vector3d n;
  if (double t = box_hit(o, d, kBoxMin + Vector3d(0, 0, z0), kBoxMax + Vector3d(0, 0, z0), &n); t < h.t) {
    h = {Hit::box, t, n};
  }
  if (double t = cylinder_hit(o, d, z0, &n); t < h.t) h = {Hit::cylinder, t, n};
  if (d.z() < -1e-12) {
    const double t = (z0 - o.z()) / d.z();
    const Vector3d p = o + t * d;
    if (t > 0 && t < h.t && p.x() >= options_.table_x0 && p.x() <= options_.table_x1 && p.y() >= options_.table_y0 &&
        p.y() <= options_.table_y1) {
      h = {Hit::table, t, Vector3d::UnitZ()};
    }
    const double tf = (z0 - 0.72 - o.z()) / d.z();  // the floor under the table
    if (h.kind == Hit::none && tf > 0) h = {Hit::floor, tf, Vector3d::UnitZ()};
  }
  if (h.kind == Hit::none) h = {Hit::wall, kInf, -Vector3d::UnitX()};
  return h;
}

bool Scene::shadowed(const Vector3d& p, const Vector3d& ball) const {
  const Vector3d o = p + 1e-6 * kToLight;
  if (sphere_hit(o, kToLight, ball, options_.ball_radius) < kInf) return true;
  const Vector3d lift(0, 0, options_.table_z);
  if (box_hit(o, kToLight, kBoxMin + lift, kBoxMax + lift, nullptr) < kInf) return true;
  return cylinder_hit(o, kToLight, options_.table_z, nullptr) < kInf;
}

Scene::View Scene::render(const Vector3d& object, const Pose& pose, Eye eye, std::uint64_t noise_seed,
                          double gain) const {
  const localise::Intrinsics& in = model_.intrinsics();
  const Eigen::Isometry3d cam = model_.camera_pose(pose, eye);
  const Vector3d origin = cam.translation();
  const Eigen::Matrix3d rot = cam.linear();
  cv::Mat image(in.height, in.width, CV_8UC3), mask(in.height, in.width, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < in.height; ++v) {
    auto* row = image.ptr<cv::Vec3b>(v);
    auto* mrow = mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < in.width; ++u) {
      const Vector3d d = (rot * Vector3d((u - in.cx) / in.fx, (v - in.cy) / in.fy, 1.0)).normalized();
      const Hit h = trace(origin, d, object);
      Vector3d colour;
      const double lambert = std::max(0.0, h.normal.dot(kToLight));
      switch (h.kind) {
        case Hit::ball: {
          mrow[u] = 255;
          const Vector3d reflected = 2 * h.normal.dot(kToLight) * h.normal - kToLight;
          const double spec = std::pow(std::max(0.0, reflected.dot(-d)), 24);
          colour = kBall * (0.30 + 0.70 * lambert) + Vector3d::Constant(110 * spec);
          break;
        }
        case Hit::box:
          colour = kBox * (0.35 + 0.65 * lambert);
          break;
        case Hit::cylinder:
          colour = kCyl * (0.35 + 0.65 * lambert);
          break;
        case Hit::table: {
          const Vector3d p = origin + h.t * d;
          colour = wood(p.x(), p.y()) * (shadowed(p, object) ? 0.55 : 1.0);
          break;
        }
        case Hit::floor:
          colour = kFloor;
          break;
        default: {
          // A plain wall, lighter higher up.
          colour = kWall * std::clamp(0.75 + 0.25 * d.z(), 0.5, 1.0);
          break;
        }
      }
      colour *= gain;
      row[u] = cv::Vec3b(cv::saturate_cast<std::uint8_t>(colour[0]), cv::saturate_cast<std::uint8_t>(colour[1]),
                         cv::saturate_cast<std::uint8_t>(colour[2]));
    }
  }
  if (options_.noise_sigma > 0) {
    cv::Mat noise(image.size(), CV_16SC3);
    cv::RNG rng(noise_seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, options_.noise_sigma);
    cv::Mat wide;
    image.convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(image, CV_8UC3);
  }
  return {image, mask};
}

cv::Rect Scene::ball_box(const Vector3d& object, const Pose& pose, Eye eye) const {
  const localise::Intrinsics& in = model_.intrinsics();
  const Vector3d c = model_.camera_pose(pose, eye).inverse() * object;
  const double r = options_.ball_radius, dist = c.norm();
  if (c.z() <= r * 1.01 || dist <= r * 1.01) return {};  // the camera is inside, beside or behind the ball
  // The outline of a sphere is the image of its tangent circle: centre c (1 - r^2/D^2), radius
  // r sqrt(1 - r^2/D^2), perpendicular to the line of sight. 64 points of it, plus two pixels for the chords.
  const Vector3d axis = c / dist;
  const Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  const Vector3d centre = c * (1 - r * r / (dist * dist));
  const double rho = r * std::sqrt(1 - r * r / (dist * dist));
  double u0 = kInf, u1 = -kInf, v0 = kInf, v1 = -kInf;
  for (int i = 0; i < 64; ++i) {
    const double a = kTwoPi * i / 64;
    const Vector3d q = centre + rho * (std::cos(a) * e1 + std::sin(a) * e2);
    if (q.z() <= 1e-6) return {0, 0, in.width, in.height};
    const double u = in.fx * q.x() / q.z() + in.cx, v = in.fy * q.y() / q.z() + in.cy;
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
  }
  const int x0 = static_cast<int>(std::floor(u0 - 2)), x1 = static_cast<int>(std::ceil(u1 + 2));
  const int y0 = static_cast<int>(std::floor(v0 - 2)), y1 = static_cast<int>(std::ceil(v1 + 2));
  return cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
}

bool Scene::ball_in_view(const Vector3d& object, const Pose& pose, Eye eye, double margin) const {
  const localise::Intrinsics& in = model_.intrinsics();
  const cv::Rect box = ball_box(object, pose, eye);
  if (box.area() == 0) return false;
  return box.x >= margin && box.y >= margin && box.x + box.width <= in.width - margin &&
         box.y + box.height <= in.height - margin;
}

cv::Mat Scene::object_mask(const Vector3d& object, const Pose& pose, Eye eye, bool occluders) const {
  const localise::Intrinsics& in = model_.intrinsics();
  cv::Mat mask(in.height, in.width, CV_8UC1, cv::Scalar(0));
  const cv::Rect box = ball_box(object, pose, eye) & cv::Rect(0, 0, in.width, in.height);
  const Eigen::Isometry3d cam = model_.camera_pose(pose, eye);
  const Vector3d origin = cam.translation();
  for (int v = box.y; v < box.y + box.height; ++v) {
    for (int u = box.x; u < box.x + box.width; ++u) {
      const Vector3d d = (cam.linear() * Vector3d((u - in.cx) / in.fx, (v - in.cy) / in.fy, 1.0)).normalized();
      const bool ball = occluders ? trace(origin, d, object).kind == Hit::ball
                                  : sphere_hit(origin, d, object, options_.ball_radius) < kInf;
      if (ball) mask.at<std::uint8_t>(v, u) = 255;
    }
  }
  return mask;
}

std::optional<Vector2d> mask_centroid(const cv::Mat& mask) {
  const cv::Moments m = cv::moments(mask, true);
  if (m.m00 <= 0) return std::nullopt;
  return Vector2d(m.m10 / m.m00, m.m01 / m.m00);
}

}  // namespace cgpip::fake_robot
