#include "scene_noise.hpp"

#include <cmath>

namespace cgpip::detail {
namespace {

double lattice(std::uint64_t seed, std::int64_t x, std::int64_t y) {
  const std::uint64_t h = mix64(seed ^ mix64(std::uint64_t(x) * 0x9E3779B97F4A7C15ULL + std::uint64_t(y)));
  return double(h >> 11) * 0x1.0p-53;
}

double smooth(double t) { return t * t * (3.0 - 2.0 * t); }

}  // namespace

std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::uint64_t SceneRng::next() {
  state_ += 0x9E3779B97F4A7C15ULL;
  return mix64(state_);
}

double SceneRng::uniform() { return double(next() >> 11) * 0x1.0p-53; }

double SceneRng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

int SceneRng::uniform_int(int lo, int hi) { return lo + int(next() % std::uint64_t(hi - lo + 1)); }

double SceneRng::gaussian() {
  const double u1 = 1.0 - uniform();  // (0, 1], so the log is finite
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

double value_noise(std::uint64_t seed, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = std::int64_t(fx), iy = std::int64_t(fy);
  const double tx = smooth(x - fx), ty = smooth(y - fy);
  const double top = lattice(seed, ix, iy) + (lattice(seed, ix + 1, iy) - lattice(seed, ix, iy)) * tx;
  const double bottom = lattice(seed, ix, iy + 1) + (lattice(seed, ix + 1, iy + 1) - lattice(seed, ix, iy + 1)) * tx;
  return top + (bottom - top) * ty;
}

double fractal_noise(std::uint64_t seed, double x, double y, int octaves) {
  double sum = 0, weight = 1, total = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += weight * value_noise(seed + std::uint64_t(o) * 7919, x, y);
    total += weight;
    weight *= 0.5;
    x *= 2.03;
    y *= 2.03;
  }
  return sum / total;
}

}  // namespace cgpip::detail
