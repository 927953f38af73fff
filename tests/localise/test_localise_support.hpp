#pragma once
// A known geometry for the localiser tests: a stereo pair of pinhole cameras in a head that pitches, rolls and
// yaws about a neck pivot (neck 0, 1, 2), and an object moving along a 3D Lissajous path in front of it. The
// localiser never sees this model; it must learn it from the samples, as the thesis' nets learned the iCub.

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "cgpip/localise/samples.hpp"

namespace cgpip::localise::testing {

struct StereoHead {
  double focal_px = 350, cx = 320, cy = 240;  // 640x480 images
  double baseline = 0.068;                    // iCub's eyes are 68 mm apart
  double eye_ahead = 0.06;                    // eyes sit ahead of the neck pivot, so rotation also translates them
  Eigen::Vector3d neck{0.35, -0.2, 0.0};      // in the robot frame, metres
  double vergence_deg = 3.0;                  // eye2, fixed

  // Robot frame: the head looks along -Z with image right = +Y and image down = +X (a right-handed camera frame).
  Eigen::Matrix3d rotation(double neck0, double neck1, double neck2) const {
    Eigen::Matrix3d base;
    base.col(0) = Eigen::Vector3d::UnitY();
    base.col(1) = Eigen::Vector3d::UnitX();
    base.col(2) = -Eigen::Vector3d::UnitZ();
    const double d = M_PI / 180.0;
    return base * Eigen::AngleAxisd(neck2 * d, Eigen::Vector3d::UnitY()).toRotationMatrix() *
           Eigen::AngleAxisd(neck0 * d, Eigen::Vector3d::UnitX()).toRotationMatrix() *
           Eigen::AngleAxisd(neck1 * d, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }

  // Pixel of `p` in one eye (side -1 left, +1 right); false when it falls behind the eye or off the image.
  bool project(const Eigen::Vector3d& p, double neck0, double neck1, double neck2, int side, double& u,
               double& v) const {
    const Eigen::Matrix3d r = rotation(neck0, neck1, neck2);
    const Eigen::Vector3d in_head = r.transpose() * (p - neck) - Eigen::Vector3d(side * baseline / 2, 0, eye_ahead);
    // Vergence turns each eye inwards by half the angle.
    const double toe = -side * vergence_deg / 2 * M_PI / 180.0;
    const Eigen::Vector3d c = Eigen::AngleAxisd(toe, Eigen::Vector3d::UnitY()).toRotationMatrix().transpose() * in_head;
    if (c.z() < 0.05) return false;
    u = cx + focal_px * c.x() / c.z();
    v = cy + focal_px * c.y() / c.z();
    return u >= 0 && u <= 2 * cx && v >= 0 && v <= 2 * cy;
  }

  static Eigen::Vector3d path(double t) {
    return Eigen::Vector3d(0.35, -0.2, -0.55) +
           0.1 * Eigen::Vector3d(std::sin(t), std::sin(2 * t + 1), std::sin(3 * t + 2));
  }

  // `count` samples at random times on the path, seen from random neck poses; all visible in both eyes.
  std::vector<Sample> samples(std::size_t count, unsigned seed) const {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> time(0, 2 * M_PI), pitch(-15, 15), roll(-10, 10), yaw(-8, 8);
    std::vector<Sample> out;
    while (out.size() < count) {
      Sample s;
      s.position = path(time(rng));
      const double n0 = pitch(rng), n1 = roll(rng), n2 = yaw(rng);
      if (!project(s.position, n0, n1, n2, -1, s.pixels[0], s.pixels[1]) ||
          !project(s.position, n0, n1, n2, +1, s.pixels[2], s.pixels[3]))
        continue;
      s.joints = {n0, n1, n2, 0, 0, vergence_deg, 0, 0, 0};
      out.push_back(s);
    }
    return out;
  }
};

}  // namespace cgpip::localise::testing
