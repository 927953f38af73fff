#include "scene_layout.hpp"

#include <algorithm>

namespace cgpip::detail {
namespace {

// BGR colours in full light. The blue is far in hue from the toys' orange, green and yellow and from the warm
// or muted table tops, under every lighting of the scenes. No toy is red or purple: their hues would wrap
// around next to the blue's, and the demo is meant to be learnt in minutes, by colour and by size (the blue
// distractors), not to be a hue puzzle.
const cv::Vec3d kBlue(200, 92, 30);
const cv::Vec3d kOthers[] = {{30, 120, 230}, {60, 165, 55}, {45, 200, 228}};

cv::Vec3d vary(SceneRng& rng, const cv::Vec3d& colour) {
  cv::Vec3d c;
  for (int i = 0; i < 3; ++i) c[i] = std::clamp(colour[i] + rng.uniform(-12, 12), 0.0, 255.0);
  return c;
}

class Placer {
 public:
  Placer(SceneRng& rng, cv::Size size, double unit) : rng_(rng), size_(size), unit_(unit) {}

  // Nearer objects look larger.
  double perspective(double base_y) const { return 0.72 + 0.38 * base_y / size_.height; }

  // Tries random spots until the object fits inside the image without touching the others (except `allowed`).
  template <class Make>
  bool place(Make make, int tries = 60, int allowed = -1) {
    for (int t = 0; t < tries; ++t) {
      const double base_y = rng_.uniform(0.3, 0.98) * size_.height;
      const double x = rng_.uniform(0, 1) * size_.width;
      SceneObject o = make(x, base_y, perspective(base_y) * unit_);
      if (fits(o, allowed)) {
        objects_.push_back(o);
        return true;
      }
    }
    return false;
  }

  bool fits(const SceneObject& o, int allowed) const {
    const cv::Rect box = object_bounds(o);
    const cv::Rect frame(2, 2, size_.width - 4, size_.height - 4);
    if ((box & frame) != box) return false;
    const int gap = int(4 * unit_) + 1;
    for (std::size_t i = 0; i < objects_.size(); ++i) {
      if (int(i) == allowed) continue;
      const cv::Rect other = object_bounds(objects_[i]);
      const cv::Rect grown(other.x - gap, other.y - gap, other.width + 2 * gap, other.height + 2 * gap);
      if (!(box & grown).empty()) return false;
    }
    return true;
  }

  void add(const SceneObject& o) { objects_.push_back(o); }
  std::vector<SceneObject>& objects() { return objects_; }
  SceneRng& rng() { return rng_; }

 private:
  SceneRng& rng_;
  cv::Size size_;
  double unit_;
  std::vector<SceneObject> objects_;
};

SceneObject cup(SceneRng& rng, const cv::Vec3d& colour, bool target, double x, double base_y, double scale) {
  SceneObject o;
  o.shape = Shape::cup;
  o.colour = vary(rng, colour);
  o.target = target;
  o.x = x;
  o.base_y = base_y;
  o.width = 46 * scale * rng.uniform(0.85, 1.15);
  o.height = o.width * rng.uniform(0.9, 1.1);
  o.handle_side = rng.chance(0.5) ? 1 : -1;
  return o;
}

SceneObject block(SceneRng& rng, const cv::Vec3d& colour, double size, double x, double base_y) {
  SceneObject o;
  o.shape = Shape::block;
  o.colour = vary(rng, colour);
  o.x = x;
  o.base_y = base_y;
  o.width = size * rng.uniform(0.9, 1.6);
  o.height = size * rng.uniform(0.8, 1.0);
  o.depth = rng.uniform(0.3, 0.45);
  o.angle = rng.uniform(-1, 1);
  return o;
}

SceneObject small_block(SceneRng& rng, double size, double x, double base_y) {
  SceneObject o = block(rng, kBlue, size, x, base_y);
  o.width = std::min(o.width, size * 1.1);  // a die, never a long brick
  return o;
}

SceneObject marble(SceneRng& rng, double scale, double x, double base_y) {
  SceneObject o;
  o.shape = Shape::marble;
  o.colour = vary(rng, kBlue);
  o.x = x;
  o.base_y = base_y;
  o.width = rng.uniform(7, 10) * scale;
  return o;
}

SceneObject pen(SceneRng& rng, double scale, double x, double base_y) {
  SceneObject o;
  o.shape = Shape::pen;
  o.colour = vary(rng, kBlue);
  o.x = x;
  o.base_y = base_y;
  o.width = rng.uniform(55, 85) * scale;
  o.height = rng.uniform(3.5, 4.5) * scale;
  o.angle = rng.uniform(-0.6, 0.6);
  if (rng.chance(0.5)) o.angle += 3.141592653589793;  // the cap at the other end
  return o;
}

// A block just in front of a blue cup, overlapping one side of it.
void add_occluder(Placer& placer, std::size_t target, double unit) {
  SceneRng& rng = placer.rng();
  const SceneObject cup = placer.objects()[target];
  for (int t = 0; t < 20; ++t) {
    const double base_y = cup.base_y + rng.uniform(4, 12) * unit;
    const double size = rng.uniform(22, 30) * placer.perspective(base_y) * unit;
    const double side = rng.chance(0.5) ? 1 : -1;
    const double offset = side * (cup.width / 2 + size / 2) * rng.uniform(0.5, 0.8);
    SceneObject o = block(rng, kOthers[rng.uniform_int(0, 2)], size, cup.x + offset, base_y);
    o.width = std::min(o.width, size * 1.2);
    if (placer.fits(o, int(target))) {
      placer.add(o);
      return;
    }
  }
}

}  // namespace

std::vector<SceneObject> layout_scene(SceneRng& rng, cv::Size size, double unit) {
  Placer placer(rng, size, unit);
  const int targets = rng.chance(0.5) ? 2 : 1;
  for (int i = 0; i < targets; ++i) {
    placer.place([&](double x, double y, double s) { return cup(rng, kBlue, true, x, y, s); }, 400);
  }
  if (rng.chance(0.35) && !placer.objects().empty()) add_occluder(placer, 0, unit);
  const int other_cups = rng.uniform_int(0, 2);
  for (int i = 0; i < other_cups; ++i) {
    const cv::Vec3d colour = kOthers[rng.uniform_int(0, 2)];
    placer.place([&](double x, double y, double s) { return cup(rng, colour, false, x, y, s); });
  }
  const int blocks = rng.uniform_int(2, 5);
  for (int i = 0; i < blocks; ++i) {
    const cv::Vec3d colour = kOthers[rng.uniform_int(0, 2)];
    placer.place([&](double x, double y, double s) { return block(rng, colour, rng.uniform(22, 34) * s, x, y); });
  }
  const int dice = rng.uniform_int(1, 3);
  for (int i = 0; i < dice; ++i) {
    placer.place([&](double x, double y, double s) { return small_block(rng, rng.uniform(8, 11) * s, x, y); });
  }
  const int marbles = rng.uniform_int(1, 4);
  for (int i = 0; i < marbles; ++i) placer.place([&](double x, double y, double s) { return marble(rng, s, x, y); });
  if (rng.chance(0.75)) placer.place([&](double x, double y, double s) { return pen(rng, s, x, y); });

  std::vector<SceneObject> objects = placer.objects();
  std::stable_sort(objects.begin(), objects.end(),
                   [](const SceneObject& a, const SceneObject& b) { return a.base_y < b.base_y; });
  return objects;
}

}  // namespace cgpip::detail
