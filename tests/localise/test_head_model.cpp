// The simplified iCub head: stereo projection and triangulation invert each other, each joint moves the
// image the way its documented sign says, and calibration files round-trip and name what is wrong.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <random>

#include "cgpip/localise/head_model.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip::localise;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {
Pose random_pose(std::mt19937_64& rng) {
  std::array<double, 9> v{};
  for (std::size_t i = 0; i < 9; ++i)
    v[i] = std::uniform_real_distribution<double>(kJointLimits[i].min, kJointLimits[i].max)(rng);
  return pose_from_vector(v);
}

// A projection as a plain vector (NaN when behind the camera), so checks can do arithmetic on it.
Vector2d pixel(const HeadModel& m, const Vector3d& point, const Pose& pose, Eye eye) {
  const auto p = m.project(point, pose, eye);
  return p ? Vector2d(p->x(), p->y()) : Vector2d::Constant(std::nan(""));
}

Pose looking_at_table() {
  Pose p;
  p.torso = {0, 0, 20};
  p.head = {-20, 0, 0, -10, 0, 3};
  return p;
}
}  // namespace

TEST_CASE("head model: project then triangulate returns the point to the micrometre", "[head_model]") {
  const HeadModel model;
  std::mt19937_64 rng(7);
  int checked = 0;
  for (int i = 0; i < 2000 && checked < 300; ++i) {
    const Pose pose = random_pose(rng);
    // A point somewhere in front of the eyes, 0.2..1.2 m away, within the field of view.
    const Eigen::Isometry3d eyes = model.eyes_pose(pose);
    const double depth = std::uniform_real_distribution<double>(0.2, 1.2)(rng);
    const double side = std::uniform_real_distribution<double>(-0.4, 0.4)(rng);
    const double up = std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
    const Vector3d point = eyes * Vector3d(depth, side * depth, up * depth);
    const auto l = model.project(point, pose, Eye::left), r = model.project(point, pose, Eye::right);
    if (!l || !r || !model.in_image(*l) || !model.in_image(*r)) continue;
    const auto tri = model.triangulate(*l, *r, pose);
    REQUIRE(tri);
    CHECK((tri->point - point).norm() < 1e-6);
    CHECK(tri->gap < 1e-9);
    ++checked;
  }
  CHECK(checked >= 300);
}

TEST_CASE("head model: frames, baseline and image centre", "[head_model]") {
  const HeadModel model;
  const Pose zero;
  const auto l = model.camera_pose(zero, Eye::left), r = model.camera_pose(zero, Eye::right);
  CHECK((l.translation() - r.translation()).norm() == Approx(0.068));
  CHECK(l.translation().y() > r.translation().y());  // the left eye is at +Y
  CHECK(l.translation().z() == Approx(0.40));        // neck 0.30 + eyes 0.10 above the waist
  // The optical axis looks along +X at the zero pose; image x is -Y and image y is -Z.
  CHECK((l.linear().col(2) - Vector3d::UnitX()).norm() < 1e-12);
  CHECK((l.linear().col(0) + Vector3d::UnitY()).norm() < 1e-12);
  CHECK((l.linear().col(1) + Vector3d::UnitZ()).norm() < 1e-12);
  const auto c = model.project(l * Vector3d(0, 0, 0.5), zero, Eye::left);
  REQUIRE(c);
  CHECK(c->x() == Approx(159.5));
  CHECK(c->y() == Approx(119.5));
  // A point to the left (+Y) appears left in the image (smaller u), a point above appears higher (smaller v).
  CHECK(pixel(model, l * Vector3d(0, 0, 0.5) + Vector3d(0, 0.05, 0), zero, Eye::left).x() < 159.5);
  CHECK(pixel(model, l * Vector3d(0, 0, 0.5) + Vector3d(0, 0, 0.05), zero, Eye::left).y() < 119.5);
  CHECK_FALSE(model.project(Vector3d(-1, 0, 0.4), zero, Eye::left));  // behind the head
}

TEST_CASE("head model: each joint moves the projections the documented way", "[head_model]") {
  const HeadModel model;
  const Pose base = looking_at_table();
  const Vector3d point(0.40, 0.02, 0.03);
  const Vector2d l0 = pixel(model, point, base, Eye::left), r0 = pixel(model, point, base, Eye::right);
  REQUIRE(model.in_image(l0));
  REQUIRE(model.in_image(r0));
  auto moved = [&](std::size_t joint, double delta, Eye eye) -> Vector2d {  // not an Eigen expression: it would dangle
    std::array<double, 9> v = joint_vector(base);
    v[joint] += delta;
    return pixel(model, point, pose_from_vector(v), eye) - (eye == Eye::left ? l0 : r0);
  };
  // Turning or looking left (neck yaw, eye version, torso yaw) moves a fixed point right in both images.
  for (std::size_t j : {std::size_t{2}, std::size_t{4}, std::size_t{6}}) {
    INFO("joint " << j);
    CHECK(moved(j, 2, Eye::left).x() > 3);
    CHECK(moved(j, 2, Eye::right).x() > 3);
  }
  // Looking up (neck pitch, eye tilt) moves it down; leaning forward (torso pitch) moves it up.
  for (std::size_t j : {std::size_t{0}, std::size_t{3}}) {
    INFO("joint " << j);
    CHECK(moved(j, 2, Eye::left).y() > 3);
    CHECK(moved(j, 2, Eye::right).y() > 3);
  }
  CHECK(moved(8, 2, Eye::left).y() < -3);
  // Converging turns the left eye right and the right eye left: the point moves left in the left image.
  CHECK(moved(5, 2, Eye::left).x() < -3);
  CHECK(moved(5, 2, Eye::right).x() > 3);
  // Rolling the head to its right (+neck roll): a point straight above the line of sight is then up and to
  // the head's left, so it appears left of where it was.
  const Vector3d above = model.eyes_pose(base) * Vector3d(0.5, 0, 0.1);
  const Vector2d a0 = pixel(model, above, base, Eye::left);
  std::array<double, 9> v = joint_vector(base);
  v[1] += 5;
  const Vector2d a1 = pixel(model, above, pose_from_vector(v), Eye::left);
  CHECK(a1.x() < a0.x());  // the head tips right, so a point above the line of sight swings to the image's left
}

TEST_CASE("head model: nearly parallel rays do not triangulate", "[head_model]") {
  const HeadModel model;
  const Pose zero;
  // The same pixel in both eyes with parallel eyes: rays meet at infinity.
  CHECK_FALSE(model.triangulate({159.5, 119.5}, {159.5, 119.5}, zero));
  // Rays that diverge meet behind the cameras.
  CHECK_FALSE(model.triangulate({140, 119.5}, {180, 119.5}, zero));
}

TEST_CASE("calibration files: save, load, and errors that name the field", "[head_model][calibration]") {
  Calibration c;
  c.intrinsics.fx = 260.5;
  c.intrinsics.cx = 161;
  c.geometry.baseline = 0.07;
  const cgpip::test::TempDir tmp("test_head");
  const auto file = tmp.path() / "calib.json";
  save_calibration(file, c);
  CHECK(load_calibration(file) == c);

  auto error_of = [](const std::string& text) {
    try {
      calibration_from_json(text, "cal.json");
    } catch (const CalibrationError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string good = calibration_to_json(Calibration{});
  CHECK(calibration_from_json(good) == Calibration{});
  CHECK_THAT(error_of("{"), Catch::Contains("cal.json: not JSON"));
  CHECK_THAT(error_of("{\"geometry\": {}}"), Catch::Contains("cal.json: intrinsics: missing"));
  auto without = [&](const std::string& group, const std::string& key) {
    auto j = good;
    const auto at = j.find("\"" + key + "\"");
    REQUIRE(at != std::string::npos);
    j.replace(at, key.size() + 2, "\"x" + key + "\"");
    INFO(group);
    return error_of(j);
  };
  CHECK_THAT(without("intrinsics", "fx"), Catch::Contains("cal.json: intrinsics.fx: missing"));
  CHECK_THAT(without("geometry", "baseline"), Catch::Contains("cal.json: geometry.baseline: missing"));
  std::string bad = good;
  bad.replace(bad.find("\"width\": 320"), 12, "\"width\": \"wide\"");
  CHECK_THAT(error_of(bad), Catch::Contains("intrinsics.width: must be a number"));
  bad = good;
  bad.replace(bad.find("\"baseline\": 0.068"), 17, "\"baseline\": -1");
  CHECK_THAT(error_of(bad), Catch::Contains("geometry.baseline: must be positive"));
  CHECK_THROWS_WITH(load_calibration(tmp.path() / "missing.json"), Catch::Contains("cannot read"));
}
