#pragma once
// The images of the noise-removal table (bench_noise): which pixels of each clean image a protocol trains and
// tests on, and the noise drawn over them, in one place so that tests/bench can check what the bench scores.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "cgpip/genome/rng.hpp"

namespace cgpip::bench {

enum class Noise { salt_pepper, gaussian };

// thesis: every image a centre crop, the protocol the thesis' table 3.1 was first reproduced with. covering:
// the training images whole, scaled down, because the training crops hold almost none of the near-white pixels
// that the test crops of chicky and coffee do, and a filter learnt on them may take a highlight for salt. The
// test images are the same in both, so the two tables' test figures compare directly.
enum class Protocol { thesis, covering };
inline const char* protocol_name(Protocol p) { return p == Protocol::thesis ? "thesis" : "covering"; }

struct NoisyPair {
  cv::Mat clean, noisy;  // CV_8UC1
};

struct NoiseImages {
  std::vector<NoisyPair> train, test;
};

// A centre crop instead of a resize: shrinking an image changes its fine detail, which is what a denoiser
// must keep, and equal sizes make the mean over all test pixels the mean of the per-image errors.
inline cv::Mat centre_crop(const cv::Mat& m, cv::Size size) {
  const int w = std::min(size.width, m.cols), h = std::min(size.height, m.rows);
  return m(cv::Rect((m.cols - w) / 2, (m.rows - h) / 2, w, h)).clone();
}

// The whole image at the size its centre crop would have, aspect ratio not kept: every training image then
// has as many pixels as in the thesis protocol, so the fitness weighs the four images as there and a run
// costs the same. Only chelsea (451x300) is squeezed; that changes the shape of its detail, not its grey
// values, which are what this protocol is for, and the noise is drawn after scaling, so it is unchanged.
// INTER_AREA averages the pixels it merges instead of sampling some of them, so the result does not alias.
inline cv::Mat scaled_whole(const cv::Mat& m, cv::Size size) {
  const cv::Size to(std::min(size.width, m.cols), std::min(size.height, m.rows));
  if (to == m.size()) return m.clone();
  cv::Mat out;
  cv::resize(m, out, to, 0, 0, cv::INTER_AREA);
  return out;
}

// cgpip::Rng rather than std:: distributions, so the noisy images are the same with every standard library.
inline cv::Mat add_noise(const cv::Mat& clean, Noise kind, Rng& rng) {
  cv::Mat noisy = clean.clone();
  const int n = static_cast<int>(noisy.total());
  uchar* p = noisy.ptr<uchar>();
  if (kind == Noise::salt_pepper) {
    // Exactly 5% of the pixels, distinct (partial Fisher-Yates): the first half black, the rest white.
    const int count = static_cast<int>(std::lround(0.05 * n));
    std::vector<int> idx(static_cast<std::size_t>(n));
    std::iota(idx.begin(), idx.end(), 0);
    for (int i = 0; i < count; ++i) {
      std::swap(idx[static_cast<std::size_t>(i)], idx[static_cast<std::size_t>(rng.uniform_int(i, n - 1))]);
      p[idx[static_cast<std::size_t>(i)]] = i < count / 2 ? 0 : 255;
    }
  } else {
    for (int i = 0; i < n; ++i) {  // Box-Muller; one normal draw per pixel
      const double u1 = 1.0 - rng.uniform01(), u2 = rng.uniform01();
      const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
      p[i] = cv::saturate_cast<uchar>(std::lround(p[i] + 16.0 * z));
    }
  }
  return noisy;
}

// `whole` are the clean grey images as read, the first `train_count` for training and the rest for test.
// Image i's noise comes from its own stream of `noise_seed`, one per image and kind, in both protocols.
inline NoiseImages noise_images(const std::vector<cv::Mat>& whole, std::size_t train_count, Protocol protocol,
                                Noise kind, cv::Size size, std::uint64_t noise_seed) {
  NoiseImages out;
  for (std::size_t i = 0; i < whole.size(); ++i) {
    const bool train = i < train_count;
    const cv::Mat clean =
        train && protocol == Protocol::covering ? scaled_whole(whole[i], size) : centre_crop(whole[i], size);
    Rng rng = Rng::derive(noise_seed, 2 * i + (kind == Noise::gaussian ? 1 : 0));
    (train ? out.train : out.test).push_back({clean, add_noise(clean, kind, rng)});
  }
  return out;
}

// The fraction of the clean pixels above `grey`: how much of the bright end a set of images shows a filter.
inline double fraction_above(const std::vector<NoisyPair>& set, int grey) {
  double above = 0, pixels = 0;
  for (const NoisyPair& p : set) {
    above += cv::countNonZero(p.clean > grey);
    pixels += static_cast<double>(p.clean.total());
  }
  return pixels > 0 ? above / pixels : 0;
}

}  // namespace cgpip::bench
