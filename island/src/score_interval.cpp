#include "cgpip/island/score_interval.hpp"

#include <algorithm>
#include <functional>
#include <stdexcept>

#include "cgpip/genome/rng.hpp"

namespace cgpip {

namespace {

double pooled_mcc(const std::vector<Confusion>& per_image, const std::vector<std::size_t>& draw) {
  Confusion sum;
  for (const std::size_t i : draw) sum += per_image[i];
  return sum.mcc();
}

// The statistic on the images as they are, then on `resamples` sets of n images drawn with replacement; the
// interval is the percentile one, the values at ranks 2.5% and 97.5%.
ScoreInterval bootstrap(std::size_t n, int resamples, std::uint64_t seed,
                        const std::function<double(const std::vector<std::size_t>&)>& statistic) {
  if (n == 0 || resamples < 1) throw std::invalid_argument("a score interval needs images and at least 1 resample");
  std::vector<std::size_t> draw(n);
  for (std::size_t i = 0; i < n; ++i) draw[i] = i;
  ScoreInterval out;
  out.value = statistic(draw);
  out.resamples = resamples;
  out.images = n;
  Rng rng(seed);
  std::vector<double> values(static_cast<std::size_t>(resamples));
  for (double& v : values) {
    for (std::size_t& i : draw) i = static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(n) - 1));
    v = statistic(draw);
  }
  std::sort(values.begin(), values.end());
  const auto at = [&](double q) {
    const auto k = static_cast<std::size_t>(q * static_cast<double>(resamples - 1) + 0.5);
    return values[std::min(k, values.size() - 1)];
  };
  out.low = at(0.025);
  out.high = at(0.975);
  return out;
}

}  // namespace

ScoreInterval mcc_interval(const std::vector<Confusion>& per_image, int resamples, std::uint64_t seed) {
  return bootstrap(per_image.size(), resamples, seed,
                   [&](const std::vector<std::size_t>& draw) { return pooled_mcc(per_image, draw); });
}

ScoreInterval paired_mcc_interval(const std::vector<std::vector<Confusion>>& runs,
                                  const std::vector<Confusion>& baseline, int resamples, std::uint64_t seed) {
  if (runs.empty()) throw std::invalid_argument("a paired score interval needs at least one run");
  for (const auto& r : runs)
    if (r.size() != baseline.size())
      throw std::invalid_argument("a paired score interval needs every run scored on the baseline's images");
  return bootstrap(baseline.size(), resamples, seed, [&](const std::vector<std::size_t>& draw) {
    double mean = 0;
    for (const auto& r : runs) mean += pooled_mcc(r, draw);
    return mean / static_cast<double>(runs.size()) - pooled_mcc(baseline, draw);
  });
}

const char* reading(const ScoreInterval& d) { return d.low > 0 ? "above" : d.high < 0 ? "below" : "not told apart"; }

}  // namespace cgpip
