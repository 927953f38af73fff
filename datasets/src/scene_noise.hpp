#pragma once
// Randomness for the demo scenes. Our own generator and hash noise rather than std:: distributions, whose output
// differs between standard libraries: the same options must give the same PNG bytes everywhere.

#include <cstdint>

namespace cgpip::detail {

std::uint64_t mix64(std::uint64_t x);  // splitmix64 finaliser: a well-spread hash of x

class SceneRng {
 public:
  explicit SceneRng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform();                      // [0, 1)
  double uniform(double lo, double hi);  // [lo, hi)
  int uniform_int(int lo, int hi);       // lo..hi inclusive
  bool chance(double p) { return uniform() < p; }
  double gaussian();  // mean 0, sd 1 (Box-Muller)

 private:
  std::uint64_t state_;
};

// Smooth value noise in 0..1 on a unit lattice, and its fractal sum over octaves (also 0..1).
double value_noise(std::uint64_t seed, double x, double y);
double fractal_noise(std::uint64_t seed, double x, double y, int octaves);

}  // namespace cgpip::detail
