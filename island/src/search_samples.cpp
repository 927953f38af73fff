#include "cgpip/island/search_samples.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "cgpip/datasets/augment.hpp"
#include "cgpip/genome/rng.hpp"

namespace cgpip {

namespace {

// Streams of Rng::derive(seed, ...) that no island uses (islands take 0, 1, 2, ...).
constexpr std::uint64_t kSelectionStream = 0x53454c4543540000ULL;
constexpr std::uint64_t kAugmentStream = 0x4155474d454e5400ULL;

}  // namespace

SearchSamples search_samples(std::span<const Sample> training, const SearchSettings& s, std::uint64_t seed) {
  SearchSamples out;
  const auto n = static_cast<int>(training.size());
  int held = 0;
  if (s.selection_share > 0 && n >= 3)
    held = std::clamp(static_cast<int>(std::lround(s.selection_share * n)), 1, n - 2);
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  Rng pick = Rng::derive(seed, kSelectionStream);
  for (int k = 0; k < held; ++k)
    std::swap(order[static_cast<std::size_t>(k)], order[static_cast<std::size_t>(pick.uniform_int(k, n - 1))]);
  std::vector<bool> is_held(static_cast<std::size_t>(n), false);
  for (int k = 0; k < held; ++k) is_held[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] = true;
  for (int i = 0; i < n; ++i)
    (is_held[static_cast<std::size_t>(i)] ? out.selection : out.evolution)
        .push_back(training[static_cast<std::size_t>(i)]);

  Rng draw = Rng::derive(seed, kAugmentStream);
  const std::size_t originals = out.evolution.size();
  for (int copy = 1; copy <= std::clamp(s.augment, 0, SearchSettings::kMaxAugment); ++copy)
    for (std::size_t i = 0; i < originals; ++i) {
      PhotometricChange c;
      c.gain = draw.uniform_real(0.75, 1.25);
      c.shift = draw.uniform_real(-30.0, 30.0);
      c.noise_sigma = draw.uniform_real(0.0, 6.0);
      c.noise_seed = draw.next();
      out.evolution.push_back(photometric_copy(out.evolution[i], c, "light" + std::to_string(copy)));
    }
  // Of the originals only: a mirrored photometric copy would add cost and no direction.
  const Mirror mirrors[] = {Mirror::left_right, Mirror::up_down, Mirror::both};
  const char* suffixes[] = {"mirror", "upside-down", "half-turn"};
  for (int m = 0; m < std::clamp(s.mirror, 0, SearchSettings::kMaxMirror); ++m)
    for (std::size_t i = 0; i < originals; ++i)
      out.evolution.push_back(mirrored_copy(out.evolution[i], mirrors[m], suffixes[m]));
  return out;
}

}  // namespace cgpip
