#include "scene_table.hpp"

#include <cmath>

namespace cgpip::detail {
namespace {

constexpr double kTwoPi = 6.283185307179586;

enum class Surface { wood, linen, gingham };

struct TableStyle {
  Surface surface = Surface::wood;
  cv::Vec3d light, dark;   // BGR
  double period = 48;      // plank width or gingham check, in texture units
  bool along_rows = true;  // wood planks run left to right (else away from the camera)
  std::uint64_t seed = 0;
};

cv::Vec3d jitter(SceneRng& rng, cv::Vec3d colour, double amount) {
  const double tone = rng.uniform(1.0 - amount, 1.0 + amount);
  return colour * tone;
}

TableStyle pick_style(SceneRng& rng) {
  TableStyle style;
  style.seed = rng.next();
  const double pick = rng.uniform();
  if (pick < 0.45) {
    style.surface = Surface::wood;
    const bool walnut = rng.chance(0.35);
    style.light = jitter(rng, walnut ? cv::Vec3d(72, 108, 152) : cv::Vec3d(110, 156, 200), 0.06);
    style.dark = jitter(rng, walnut ? cv::Vec3d(34, 56, 92) : cv::Vec3d(58, 96, 146), 0.06);
    style.period = rng.uniform(40, 58);
    style.along_rows = rng.chance(0.6);
  } else if (pick < 0.75) {
    style.surface = Surface::linen;
    static const cv::Vec3d kLinen[] = {{172, 200, 214}, {140, 172, 160}, {150, 166, 182}};
    style.light = jitter(rng, kLinen[rng.uniform_int(0, 2)], 0.05);
    style.dark = style.light * 0.8;
  } else {
    style.surface = Surface::gingham;
    style.light = jitter(rng, cv::Vec3d(200, 224, 236), 0.03);
    style.dark = rng.chance(0.7) ? cv::Vec3d(40, 112, 196) : cv::Vec3d(70, 132, 56);  // ochre or green checks
    style.period = rng.uniform(20, 30);
  }
  return style;
}

cv::Vec3d mix(const cv::Vec3d& a, const cv::Vec3d& b, double t) { return a + (b - a) * t; }

double fraction(double v) { return v - std::floor(v); }

cv::Vec3d wood(const TableStyle& s, double tx, double ty) {
  const double along = s.along_rows ? tx : ty, across = s.along_rows ? ty : tx;
  const double plank = std::floor(across / s.period);
  const double local = across - plank * s.period;
  const std::uint64_t plank_seed = s.seed + std::uint64_t(std::int64_t(plank) + 1000) * 131;
  const double tone = 0.88 + 0.24 * value_noise(plank_seed, 0.5, 0.5);
  const double warp = 7.0 * fractal_noise(plank_seed, along * 0.012, local * 0.05, 3);
  const double rings = std::pow(0.5 + 0.5 * std::sin(kTwoPi * (local + warp) / 5.5), 4.0);
  const double fibre = value_noise(plank_seed ^ 0x5151, along * 0.09, local * 1.3);
  const double blotch = fractal_noise(plank_seed ^ 0xB10, along * 0.02, local * 0.04, 2);
  cv::Vec3d c = mix(s.light, s.dark, 0.45 * rings + 0.25 * fibre + 0.3 * blotch) * tone;
  const double joint_length = 5.0 * s.period;
  const double joint = fraction((along + 997.0 * value_noise(plank_seed, 3.5, 0.5)) / joint_length) * joint_length;
  if (local < 1.1 || joint < 1.1) c *= 0.55;  // seams between boards
  return c;
}

double weave(const TableStyle& s, double tx, double ty) {
  const double threads = 0.5 * std::sin(kTwoPi * tx / 3.1) * std::sin(kTwoPi * ty / 3.1);
  const double slub = value_noise(s.seed ^ 0x7777, tx * 0.35, ty * 0.05) - 0.5;
  const double folds = fractal_noise(s.seed ^ 0xF01D, tx * 0.012, ty * 0.012, 3) - 0.5;
  return 1.0 + 0.05 * threads + 0.06 * slub + 0.22 * folds;
}

cv::Vec3d linen(const TableStyle& s, double tx, double ty) {
  const double speckle = value_noise(s.seed ^ 0x99, tx * 0.7, ty * 0.7);
  return mix(s.light, s.dark, 0.25 * speckle) * weave(s, tx, ty);
}

cv::Vec3d gingham(const TableStyle& s, double tx, double ty) {
  const int bands = (fraction(tx / s.period) < 0.5) + (fraction(ty / s.period) < 0.5);
  const cv::Vec3d c = bands == 0 ? s.light : bands == 1 ? mix(s.light, s.dark, 0.5) : s.dark;
  return c * weave(s, tx, ty);
}

}  // namespace

cv::Mat render_table(SceneRng& rng, cv::Size size, double unit) {
  const TableStyle style = pick_style(rng);
  const double shift_x = rng.uniform(0, 400), shift_y = rng.uniform(0, 400);
  cv::Mat table(size, CV_32FC3);
  const double h = size.height;
  for (int y = 0; y < size.height; ++y) {
    // Texture units per pixel grow towards the far (top) edge: a simple perspective of the table plane.
    const double depth = 0.55 + 0.45 * (y + 0.5) / h;
    const double ty = h / unit / 0.45 * std::log(depth) + shift_y;
    auto* row = table.ptr<cv::Vec3f>(y);
    for (int x = 0; x < size.width; ++x) {
      const double tx = (x + 0.5 - size.width / 2.0) / depth / unit + shift_x;
      const cv::Vec3d c = style.surface == Surface::wood    ? wood(style, tx, ty)
                          : style.surface == Surface::linen ? linen(style, tx, ty)
                                                            : gingham(style, tx, ty);
      row[x] = cv::Vec3f(float(c[0]), float(c[1]), float(c[2]));
    }
  }
  return table;
}

}  // namespace cgpip::detail
