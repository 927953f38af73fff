#pragma once
// cgpip::ops: the image functions of CGP-IP (Leitner's thesis, appendix A), one inline function each.
//
// This header is deliberately self-contained: it depends only on OpenCV (core + imgproc) and the standard
// library, so that the code exporter can copy it verbatim next to generated C++ filters. Generated code and
// the interpreter therefore run the very same implementation and agree pixel for pixel.
//
// Contract of every image function below:
//   * inputs are non-empty CV_32FC1 images whose pixels are finite; every function keeps its output
//     within [-kLimit, kLimit] (functions that can grow clamp to it; the smoothing and interpolating
//     ones, which cannot leave the range of their inputs, may exceed it by float rounding only, a few
//     ulps), so chained calls stay in that domain;
//   * the result is a NEW CV_32FC1 image of the size of the first input, every pixel finite;
//   * any parameter value is accepted: parameters are sanitised by the rules documented on each function
//     (the gene ranges are P0 -255..255, P1/P2 -16..16, frequency 0..16, orientation -8..8, but values
//     outside them, NaN and infinities are handled too);
//   * the functions are pure, deterministic and thread-safe (they keep no state).
//
// Border rule: unless a function says otherwise, neighbourhood filters use OpenCV's default border,
// BORDER_REFLECT_101 (gfedcb|abcdefgh|gfedcba). Morphology (localMin, localMax, erode, dilate) ignores
// pixels outside the image (OpenCV's default morphology border), medianBlur replicates the edge pixels.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace cgpip::ops {

// ---------------------------------------------------------------------------------------------------------
// Limits and parameter sanitising
// ---------------------------------------------------------------------------------------------------------

/// Pixel values are kept within [-kLimit, kLimit]. Functions whose output can grow beyond the range of
/// their inputs clamp to it (and map NaN to 0), so that no chain of functions can overflow to Inf.
inline constexpr float kLimit = 1.0e6f;

/// Largest |P1| / |P2| used for neighbourhood sizes: the gene range is -16..16, bigger values are
/// clamped to it, so kernels are never larger than 17×17 whatever the gene holds.
inline constexpr int kMaxNeighbourhoodParam = 16;

/// Gabor kernel size of gabor and gaborDown.
inline constexpr int kGaborSize = 11;

/// Clamps any int to [lo, hi] (lo <= hi).
inline int clamp_int(int v, int lo, int hi) { return v < lo ? lo : (v > hi ? hi : v); }

/// Clamps one pixel value to [-kLimit, kLimit]; NaN becomes 0 and ±Inf the nearest limit.
/// (Written as two selects and a NaN mask so that compilers vectorise it without fast-math.)
inline float clamp_value(float v) {
  float m = v > -kLimit ? v : -kLimit;
  m = m < kLimit ? m : kLimit;
  return v == v ? m : 0.0f;
}

/// Sanitises the real parameter P0 for use as a pixel value: NaN becomes 0, the value is clamped to
/// [-kLimit, kLimit] and rounded to float.
inline float real_param(double p0) {
  if (!(p0 == p0)) return 0.0f;
  if (p0 >= static_cast<double>(kLimit)) return kLimit;
  if (p0 <= -static_cast<double>(kLimit)) return -kLimit;
  return static_cast<float>(p0);
}

/// Neighbourhood size rule, used by every function with a P1×P2 neighbourhood (width from P1, height
/// from P2): max(3, |p| | 1) with p first clamped to -16..16, i.e. always odd, 3..17. Sizes: 0,±1,±2,±3
/// give 3; ±4,±5 give 5; ... ±16 give 17. Safe for any int (also INT_MIN).
inline int odd_size(int p) {
  int a = clamp_int(p, -kMaxNeighbourhoodParam, kMaxNeighbourhoodParam);
  a = a < 0 ? -a : a;
  return std::max(3, a | 1);
}

/// Scale factor rule of reScale and gaborDown: 1 + min(7, int(|p0|) / 32), i.e. 1..8 (|p0| < 32 gives 1,
/// 32..63 gives 2, ..., >= 224 gives 8). NaN counts as 0, ±Inf and huge values as 8.
inline int scale_factor(double p0) {
  if (!(p0 == p0)) return 1;
  const double a = std::abs(p0);
  if (a >= 256.0) return 8;
  return 1 + std::min(7, static_cast<int>(a) / 32);
}

/// The sigma OpenCV documents for a Gaussian kernel of size k when none is given:
/// 0.3·((k − 1)·0.5 − 1) + 0.8. gauss, gauss2 and unsharpen pass it explicitly, so OpenCV's small fixed
/// kernel tables for k <= 7 are never used and the kernel is always the sampled, normalised Gaussian.
inline double gauss_sigma(int k) { return 0.3 * ((k - 1) * 0.5 - 1.0) + 0.8; }

/// The largest float <= t, so that for every float x: x > t (compared exactly, in double) holds iff
/// x > threshold_float(t). NaN counts as 0. Used by threshold and binarize, so that thresholds are
/// compared exactly as doubles whatever OpenCV does internally.
inline float threshold_float(double t) {
  constexpr double fmax = static_cast<double>(std::numeric_limits<float>::max());
  if (!(t == t)) return 0.0f;
  if (t >= fmax) return std::numeric_limits<float>::max();
  if (t < -fmax) return -std::numeric_limits<float>::infinity();
  float f = static_cast<float>(t);
  if (static_cast<double>(f) > t) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

/// Down-sampled size for a scale factor f >= 1: ceil(size / f), at least 1×1.
inline cv::Size down_size(cv::Size s, int f) {
  return {std::max(1, (s.width + f - 1) / f), std::max(1, (s.height + f - 1) / f)};
}

// ---------------------------------------------------------------------------------------------------------
// Helpers for the engine and for generated code
// ---------------------------------------------------------------------------------------------------------

/// Binary mask of a program output (CV_32FC1): CV_8UC1, 255 where out > threshold (or out <= threshold
/// when inverse), else 0. The comparison is exact against the double threshold; a NaN threshold counts
/// as 0. One pass (cv::compare).
inline cv::Mat binarize(const cv::Mat& out, double threshold, bool inverse) {
  cv::Mat mask;
  cv::compare(out, static_cast<double>(threshold_float(threshold)), mask, inverse ? cv::CMP_LE : cv::CMP_GT);
  return mask;
}

/// The output saturated to 8 bits (CV_8UC1): each pixel rounded to the nearest integer (ties to even)
/// and clamped to 0..255, as cv::Mat::convertTo does.
inline cv::Mat saturate8(const cv::Mat& out) {
  cv::Mat u8;
  out.convertTo(u8, CV_8U);
  return u8;
}

/// Binary mask by Otsu's threshold, chosen anew on every image: a program that ends in one global
/// constant fails on images whose brightness differs from the training images, and Otsu re-thresholds
/// each one. Computed on saturate8(out), because OpenCV's Otsu takes 8-bit images only: 255 where
/// saturate8(out) > t (inverse: <= t), t being Otsu's threshold of that image.
inline cv::Mat otsu_mask(const cv::Mat& out, bool inverse) {
  cv::Mat mask;
  cv::threshold(saturate8(out), mask, 0.0, 255.0,
                (inverse ? cv::THRESH_BINARY_INV : cv::THRESH_BINARY) | cv::THRESH_OTSU);
  return mask;
}

/// Binary mask by a local adaptive threshold: 255 where saturate8(out) > (the mean of its
/// (2·block_radius+1)² neighbourhood) − offset (inverse: the complement), as cv::adaptiveThreshold with
/// ADAPTIVE_THRESH_MEAN_C computes it (the mean rounded to 8 bit, the border replicated). This follows
/// shading across one image, which neither a global nor a per-image threshold can. block_radius is
/// clamped to 1..255.
inline cv::Mat adaptive_mask(const cv::Mat& out, int block_radius, int offset, bool inverse) {
  cv::Mat mask;
  const int r = std::clamp(block_radius, 1, 255);
  cv::adaptiveThreshold(saturate8(out), mask, 255.0, cv::ADAPTIVE_THRESH_MEAN_C,
                        inverse ? cv::THRESH_BINARY_INV : cv::THRESH_BINARY, 2 * r + 1, static_cast<double>(offset));
  return mask;
}

/// A pixel vote of masks (CV_8UC1, 0/255, one size): 255 where at least `quorum` of them are 255, else 0.
/// Runs of one search differ most on new images, and a vote of several runs' masks averages that spread
/// (docs/generalisation.md). quorum <= 0 marks every pixel; more than masks.size() marks none. Counted in 8-bit
/// sums of mask/255, so it holds for up to 255 masks.
inline cv::Mat vote(const std::vector<cv::Mat>& masks, int quorum) {
  CV_Assert(!masks.empty() && masks.size() <= 255);
  cv::Mat count = cv::Mat::zeros(masks.front().size(), CV_8UC1), one;
  for (const cv::Mat& m : masks) {
    CV_Assert(m.type() == CV_8UC1 && m.size() == count.size());
    cv::threshold(m, one, 0.0, 1.0, cv::THRESH_BINARY);
    count += one;
  }
  cv::Mat mask;
  cv::compare(count, static_cast<double>(quorum), mask, cv::CMP_GE);
  return mask;
}

namespace detail {

/// dst(p) = f(a(p)) for every pixel, one pass, into a new CV_32FC1 image.
template <class F>
inline cv::Mat map1(const cv::Mat& a, F f) {
  cv::Mat dst(a.size(), CV_32FC1);
  int rows = a.rows, cols = a.cols;
  if (a.isContinuous()) {
    cols *= rows;
    rows = 1;
  }
  for (int r = 0; r < rows; ++r) {
    const float* s = a.ptr<float>(r);
    float* d = dst.ptr<float>(r);
    for (int c = 0; c < cols; ++c) d[c] = f(s[c]);
  }
  return dst;
}

/// dst(p) = f(a(p), b(p)) for every pixel, one pass, into a new CV_32FC1 image. b must have a's size.
template <class F>
inline cv::Mat map2(const cv::Mat& a, const cv::Mat& b, F f) {
  CV_Assert(a.size() == b.size());
  cv::Mat dst(a.size(), CV_32FC1);
  int rows = a.rows, cols = a.cols;
  if (a.isContinuous() && b.isContinuous()) {
    cols *= rows;
    rows = 1;
  }
  for (int r = 0; r < rows; ++r) {
    const float* s = a.ptr<float>(r);
    const float* t = b.ptr<float>(r);
    float* d = dst.ptr<float>(r);
    for (int c = 0; c < cols; ++c) d[c] = f(s[c], t[c]);
  }
  return dst;
}

/// m(p) = f(m(p)) in place.
template <class F>
inline void apply(cv::Mat& m, F f) {
  int rows = m.rows, cols = m.cols;
  if (m.isContinuous()) {
    cols *= rows;
    rows = 1;
  }
  for (int r = 0; r < rows; ++r) {
    float* d = m.ptr<float>(r);
    for (int c = 0; c < cols; ++c) d[c] = f(d[c]);
  }
}

/// Clamps m to [-kLimit, kLimit] in place (NaN becomes 0) and returns it.
inline cv::Mat clamp(cv::Mat m) {
  apply(m, [](float v) { return clamp_value(v); });
  return m;
}

/// A new image of a's size, every pixel v (std::fill: much faster than cv::Mat's Scalar constructor).
inline cv::Mat filled(const cv::Mat& a, float v) {
  cv::Mat dst(a.size(), CV_32FC1);
  std::fill_n(dst.ptr<float>(), dst.total(), v);
  return dst;
}

/// Minimum and maximum of a (one pass, eight independent lanes so that it vectorises).
inline void min_max(const cv::Mat& a, float& mn, float& mx) {
  float lo[8], hi[8];
  const float first = a.ptr<float>(0)[0];
  for (int k = 0; k < 8; ++k) lo[k] = hi[k] = first;
  int rows = a.rows, cols = a.cols;
  if (a.isContinuous()) {
    cols *= rows;
    rows = 1;
  }
  for (int r = 0; r < rows; ++r) {
    const float* s = a.ptr<float>(r);
    int c = 0;
    for (; c + 8 <= cols; c += 8) {
      for (int k = 0; k < 8; ++k) {
        const float v = s[c + k];
        lo[k] = v < lo[k] ? v : lo[k];
        hi[k] = v > hi[k] ? v : hi[k];
      }
    }
    for (; c < cols; ++c) {
      lo[0] = s[c] < lo[0] ? s[c] : lo[0];
      hi[0] = s[c] > hi[0] ? s[c] : hi[0];
    }
  }
  mn = lo[0];
  mx = hi[0];
  for (int k = 1; k < 8; ++k) {
    mn = lo[k] < mn ? lo[k] : mn;
    mx = hi[k] > mx ? hi[k] : mx;
  }
}

/// Mean over the w×h box around each pixel (BORDER_REFLECT_101). Small boxes (w + h <= 14) use a
/// separable float filter with taps 1/w and 1/h, larger ones cv::boxFilter's running sums (which cost the
/// same for any size); both give the box mean up to float rounding, the choice only depends on (w, h).
inline cv::Mat box_mean(const cv::Mat& a, int w, int h) {
  cv::Mat dst;
  if (w + h <= 14) {
    const cv::Mat kx(1, w, CV_32F, cv::Scalar(1.0 / w)), ky(h, 1, CV_32F, cv::Scalar(1.0 / h));
    cv::sepFilter2D(a, dst, CV_32F, kx, ky);
  } else {
    cv::boxFilter(a, dst, CV_32F, cv::Size(w, h));
  }
  return dst;
}

/// Mean of a² over the w×h box around each pixel (BORDER_REFLECT_101), split like box_mean.
inline cv::Mat box_mean_sq(const cv::Mat& a, int w, int h) {
  if (w + h <= 14) return box_mean(a.mul(a), w, h);
  cv::Mat dst;
  cv::sqrBoxFilter(a, dst, CV_32F, cv::Size(w, h));
  return dst;
}

/// Largest kernel area that cv::filter2D still computes directly (above ~130 taps it switches to a DFT,
/// which is 2-3x slower on frame-sized images).
inline constexpr int kMaxDirectTaps = 129;

/// Same as cv::filter2D(a, dst, CV_32F, k) (correlation, anchor at the kernel centre, BORDER_REFLECT_101),
/// but always computed directly: a kernel larger than kMaxDirectTaps is split into strips of rows, each
/// applied to a reflect-101-padded copy of a, and the strips' results are summed in order.
inline cv::Mat filter(const cv::Mat& a, const cv::Mat& k) {
  cv::Mat dst;
  const int strip = std::max(1, kMaxDirectTaps / k.cols);
  if (k.rows <= strip) {
    cv::filter2D(a, dst, CV_32F, k);
    return dst;
  }
  const int ax = k.cols / 2, ay = k.rows / 2;
  cv::Mat ext;
  cv::copyMakeBorder(a, ext, ay, k.rows - 1 - ay, ax, k.cols - 1 - ax, cv::BORDER_REFLECT_101);
  for (int r0 = 0; r0 < k.rows; r0 += strip) {
    const int n = std::min(strip, k.rows - r0);
    // A ROI of ext: the filter reads the pixels it needs beyond the ROI from ext itself (no
    // BORDER_ISOLATED), so with anchor (0, 0) it sums exactly rows r0..r0+n-1 of the kernel.
    const cv::Mat src = ext(cv::Rect(0, r0, a.cols, a.rows));
    cv::Mat part;
    cv::filter2D(src, part, CV_32F, k.rowRange(r0, r0 + n), cv::Point(0, 0));
    if (dst.empty()) {
      dst = part;
    } else {
      dst += part;
    }
  }
  return dst;
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------------------
// Arithmetic (table A.1)
// ---------------------------------------------------------------------------------------------------------

/// add: a + b per pixel, clamped to ±kLimit.
inline cv::Mat add(const cv::Mat& a, const cv::Mat& b) {
  return detail::map2(a, b, [](float x, float y) { return clamp_value(x + y); });
}

/// sub: a − b per pixel, clamped to ±kLimit.
inline cv::Mat sub(const cv::Mat& a, const cv::Mat& b) {
  return detail::map2(a, b, [](float x, float y) { return clamp_value(x - y); });
}

/// mul: a · b per pixel, clamped to ±kLimit.
inline cv::Mat mul(const cv::Mat& a, const cv::Mat& b) {
  return detail::map2(a, b, [](float x, float y) { return clamp_value(x * y); });
}

/// absDiff: |a − b| per pixel, clamped to kLimit (two inputs at ±kLimit would give 2·kLimit).
inline cv::Mat absDiff(const cv::Mat& a, const cv::Mat& b) {
  return detail::map2(a, b, [](float x, float y) { return clamp_value(std::abs(x - y)); });
}

/// avg: (a + b) / 2 per pixel, computed as 0.5·a + 0.5·b so it cannot overflow; stays within the inputs'
/// range, no clamp needed.
inline cv::Mat avg(const cv::Mat& a, const cv::Mat& b) {
  return detail::map2(a, b, [](float x, float y) { return 0.5f * x + 0.5f * y; });
}

/// max: per-pixel maximum of a and b.
inline cv::Mat max(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat dst;
  cv::max(a, b, dst);
  return dst;
}

/// min: per-pixel minimum of a and b.
inline cv::Mat min(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat dst;
  cv::min(a, b, dst);
  return dst;
}

/// const: an image of like's size whose every pixel is P0, sanitised by real_param (NaN → 0, clamped to
/// ±kLimit). like is only used for its size.
inline cv::Mat constant(const cv::Mat& like, double p0) { return detail::filled(like, real_param(p0)); }

/// addc: a + P0 per pixel (P0 by real_param), clamped to ±kLimit.
inline cv::Mat addc(const cv::Mat& a, double p0) {
  const float c = real_param(p0);
  return detail::map1(a, [c](float x) { return clamp_value(x + c); });
}

/// subc: a − P0 per pixel (P0 by real_param), clamped to ±kLimit.
inline cv::Mat subc(const cv::Mat& a, double p0) {
  const float c = real_param(p0);
  return detail::map1(a, [c](float x) { return clamp_value(x - c); });
}

/// mulc: a · P0 per pixel (P0 by real_param), clamped to ±kLimit.
inline cv::Mat mulc(const cv::Mat& a, double p0) {
  const float c = real_param(p0);
  return detail::map1(a, [c](float x) { return clamp_value(x * c); });
}

/// log: ln(1 + |a|) per pixel, defined everywhere; at most ln(1 + kLimit) ≈ 13.8.
inline cv::Mat log(const cv::Mat& a) {
  cv::Mat dst = detail::map1(a, [](float x) { return 1.0f + std::abs(x); });
  cv::log(dst, dst);
  return dst;
}

/// Input cap of exp: a float just below ln(kLimit), so that exp never exceeds kLimit.
inline constexpr float kExpMaxInput = 13.8155f;

/// exp: e^min(a, ln kLimit) per pixel (ln kLimit rounded down to kExpMaxInput = 13.8155), so the result
/// lies in (0, kLimit]; very negative inputs give 0.
inline cv::Mat exp(const cv::Mat& a) {
  cv::Mat dst = detail::map1(a, [](float x) { return std::min(x, kExpMaxInput); });
  cv::exp(dst, dst);
  return dst;
}

/// sqrt: sqrt(|a|) per pixel, defined everywhere.
inline cv::Mat sqrt(const cv::Mat& a) {
  cv::Mat dst = detail::map1(a, [](float x) { return std::abs(x); });
  cv::sqrt(dst, dst);
  return dst;
}

// ---------------------------------------------------------------------------------------------------------
// Thresholds and normalising (tables A.2, A.3)
// ---------------------------------------------------------------------------------------------------------

/// threshold: 255 where a > P0, else 0. P0 is used as is (compared exactly as a double, see
/// threshold_float); NaN counts as 0.
inline cv::Mat threshold(const cv::Mat& a, double p0) {
  cv::Mat dst;
  cv::threshold(a, dst, static_cast<double>(threshold_float(p0)), 255.0, cv::THRESH_BINARY);
  return dst;
}

/// thresholdbw: 255 where a > 64, else 0.
inline cv::Mat thresholdbw(const cv::Mat& a) {
  cv::Mat dst;
  cv::threshold(a, dst, 64.0, 255.0, cv::THRESH_BINARY);
  return dst;
}

/// normalize: min-max normalisation to 0..255: 255·(a − min)/(max − min), computed as (a − min)·s so
/// that huge offsets do not cancel, and clamped to [0, 255] against rounding. A constant image gives 0.
/// Every step is one SIMD pass of OpenCV's.
inline cv::Mat normalize(const cv::Mat& a) {
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(a, &lo, &hi);
  if (!(hi > lo)) return detail::filled(a, 0.0f);
  cv::Mat shifted, dst;
  cv::subtract(a, cv::Scalar(lo), shifted);
  shifted.convertTo(dst, CV_32F, 255.0 / (hi - lo));
  cv::max(dst, 0.0, dst);
  cv::min(dst, 255.0, dst);
  return dst;
}

/// minc (table "min(P0)"): min(a, P0) per pixel, P0 by real_param (NaN → 0, clamped to ±kLimit).
inline cv::Mat minc(const cv::Mat& a, double p0) {
  cv::Mat dst;
  cv::min(a, static_cast<double>(real_param(p0)), dst);
  return dst;
}

/// maxc (table "max(P0)"): max(a, P0) per pixel, P0 by real_param (NaN → 0, clamped to ±kLimit).
inline cv::Mat maxc(const cv::Mat& a, double p0) {
  cv::Mat dst;
  cv::max(a, static_cast<double>(real_param(p0)), dst);
  return dst;
}

/// localNormalize: 128 + 64·(a − μ)/(σ + 1), where μ and σ are the mean and standard deviation of a over
/// the odd_size(P1)×odd_size(P2) box around each pixel (detail::box_mean, BORDER_REFLECT_101);
/// σ² = E[a²] − μ² is clamped at 0 against rounding. Result clamped to ±kLimit.
inline cv::Mat localNormalize(const cv::Mat& a, int p1, int p2) {
  const int w = odd_size(p1), h = odd_size(p2);
  const cv::Mat mu = detail::box_mean(a, w, h);
  cv::Mat sd = detail::box_mean_sq(a, w, h);
  // sd = sqrt(max(E[a²] − μ², 0)) in place; the variance is formed in double, where μ·μ is exact, so the
  // result does not depend on whether the compiler contracts it into an FMA.
  for (int r = 0; r < a.rows; ++r) {
    const float* m = mu.ptr<float>(r);
    float* v = sd.ptr<float>(r);
    for (int c = 0; c < a.cols; ++c) {
      const double mean = m[c];
      const float var = static_cast<float>(static_cast<double>(v[c]) - mean * mean);
      v[c] = var > 0.0f ? var : 0.0f;
    }
  }
  cv::sqrt(sd, sd);
  cv::Mat dst(a.size(), CV_32FC1);
  for (int r = 0; r < a.rows; ++r) {
    const float* x = a.ptr<float>(r);
    const float* m = mu.ptr<float>(r);
    const float* s = sd.ptr<float>(r);
    float* d = dst.ptr<float>(r);
    for (int c = 0; c < a.cols; ++c) d[c] = clamp_value(128.0f + 64.0f * (x[c] - m[c]) / (s[c] + 1.0f));
  }
  return dst;
}

// ---------------------------------------------------------------------------------------------------------
// Filters (table A.2)
// ---------------------------------------------------------------------------------------------------------

/// laplace: cv::Laplacian with ksize 3, i.e. the kernel [2 0 2; 0 −8 0; 2 0 2]; clamped to ±kLimit.
inline cv::Mat laplace(const cv::Mat& a) {
  cv::Mat dst;
  cv::Laplacian(a, dst, CV_32F, 3);
  return detail::clamp(std::move(dst));
}

/// gauss: Gaussian blur with a 5×5 kernel, sigma = gauss_sigma(5) = 1.1 in both directions.
inline cv::Mat gauss(const cv::Mat& a) {
  cv::Mat dst;
  cv::GaussianBlur(a, dst, cv::Size(5, 5), gauss_sigma(5), gauss_sigma(5));
  return dst;
}

/// gauss2: Gaussian blur with an odd_size(P1)×odd_size(P2) kernel (width from P1, height from P2), sigma
/// from each size by gauss_sigma.
inline cv::Mat gauss2(const cv::Mat& a, int p1, int p2) {
  const int w = odd_size(p1), h = odd_size(p2);
  cv::Mat dst;
  cv::GaussianBlur(a, dst, cv::Size(w, h), gauss_sigma(w), gauss_sigma(h));
  return dst;
}

/// sobelx: cv::Sobel, x order 1, y order 0, ksize 3; clamped to ±kLimit.
inline cv::Mat sobelx(const cv::Mat& a) {
  cv::Mat dst;
  cv::Sobel(a, dst, CV_32F, 1, 0, 3);
  return detail::clamp(std::move(dst));
}

/// sobely: cv::Sobel, x order 0, y order 1, ksize 3; clamped to ±kLimit.
inline cv::Mat sobely(const cv::Mat& a) {
  cv::Mat dst;
  cv::Sobel(a, dst, CV_32F, 0, 1, 3);
  return detail::clamp(std::move(dst));
}

/// sobel: cv::Sobel with ksize 3, x order |P1| mod 3, y order |P2| mod 3 (0..2, which ksize 3 supports;
/// computed as |P % 3|, safe for any int); if both are 0 the x order becomes 1. Clamped to ±kLimit.
inline cv::Mat sobel(const cv::Mat& a, int p1, int p2) {
  int dx = std::abs(p1 % 3), dy = std::abs(p2 % 3);
  if (dx == 0 && dy == 0) dx = 1;
  cv::Mat dst;
  cv::Sobel(a, dst, CV_32F, dx, dy, 3);
  return detail::clamp(std::move(dst));
}

/// smoothMedian: median filter (cv::medianBlur, edge pixels replicated), 5×5 if |P1| >= 4 else 3×3 (any
/// int): OpenCV's float median supports only these two sizes, so odd_size(P1) cannot be used here.
inline cv::Mat smoothMedian(const cv::Mat& a, int p1) {
  cv::Mat dst;
  cv::medianBlur(a, dst, (p1 >= 4 || p1 <= -4) ? 5 : 3);
  return dst;
}

/// smoothBilateral: cv::bilateralFilter with d = 5 (a disc of radius 2), sigmaColor = 25, sigmaSpace = 5,
/// on saturate8(a) (like canny): the 8-bit filter weighs colours exactly through a 256-entry table and
/// runs 2.5 times faster than the float one, and images are nominally 0..255 anyway. The result holds
/// whole numbers 0..255.
inline cv::Mat smoothBilateral(const cv::Mat& a) {
  cv::Mat filtered, dst;
  cv::bilateralFilter(saturate8(a), filtered, 5, 25.0, 5.0);
  filtered.convertTo(dst, CV_32F);
  return dst;
}

/// smoothBlur: normalised 5×5 box blur (detail::box_mean, BORDER_REFLECT_101).
inline cv::Mat smoothBlur(const cv::Mat& a) { return detail::box_mean(a, 5, 5); }

/// unsharpen: 2·a − gauss(a) (unsharp mask with the 5×5 Gaussian of gauss), clamped to ±kLimit.
inline cv::Mat unsharpen(const cv::Mat& a) {
  cv::Mat g;
  cv::GaussianBlur(a, g, cv::Size(5, 5), gauss_sigma(5), gauss_sigma(5));
  return detail::map2(a, g, [](float x, float y) { return clamp_value(2.0f * x - y); });
}

// ---------------------------------------------------------------------------------------------------------
// Circular shifts (table A.2)
// ---------------------------------------------------------------------------------------------------------

/// Circular shift: out(r, c) = a((r − dy) mod rows, (c − dx) mod cols), i.e. content moves dx columns to
/// the right and dy rows down, wrapping around. Any int shift is valid (taken modulo the size).
inline cv::Mat shift(const cv::Mat& a, int dx, int dy) {
  const int w = a.cols, h = a.rows;
  const int sx = ((dx % w) + w) % w;
  const int sy = ((dy % h) + h) % h;
  cv::Mat dst(a.size(), CV_32FC1);
  const std::size_t tail = static_cast<std::size_t>(w - sx) * sizeof(float);
  const std::size_t head = static_cast<std::size_t>(sx) * sizeof(float);
  for (int r = 0; r < h; ++r) {
    int sr = r - sy;
    if (sr < 0) sr += h;
    const float* s = a.ptr<float>(sr);
    float* d = dst.ptr<float>(r);
    std::memcpy(d + sx, s, tail);
    if (head) std::memcpy(d, s + (w - sx), head);
  }
  return dst;
}

/// shiftDown: circular shift by one row down (row r moves to row r + 1, the last row to row 0).
inline cv::Mat shiftDown(const cv::Mat& a) { return shift(a, 0, 1); }

/// shiftUp: circular shift by one row up (row r moves to row r − 1, row 0 to the last row).
inline cv::Mat shiftUp(const cv::Mat& a) { return shift(a, 0, -1); }

/// shiftLeft: circular shift by one column left (column c moves to c − 1, column 0 to the last one).
inline cv::Mat shiftLeft(const cv::Mat& a) { return shift(a, -1, 0); }

/// shiftRight: circular shift by one column right (column c moves to c + 1, the last column to 0).
inline cv::Mat shiftRight(const cv::Mat& a) { return shift(a, 1, 0); }

/// shiftX: circular shift by P1 columns (positive = right), P1 taken modulo the width.
inline cv::Mat shiftX(const cv::Mat& a, int p1) { return shift(a, p1, 0); }

/// shiftY: circular shift by P2 rows (positive = down), P2 taken modulo the height.
inline cv::Mat shiftY(const cv::Mat& a, int p2) { return shift(a, 0, p2); }

/// shiftXY: circular shift by P1 columns right and P2 rows down, each modulo the size.
inline cv::Mat shiftXY(const cv::Mat& a, int p1, int p2) { return shift(a, p1, p2); }

// ---------------------------------------------------------------------------------------------------------
// Gabor (table A.2)
// ---------------------------------------------------------------------------------------------------------

/// The Gabor kernel of a node, width×height: cv::getGaborKernel with theta = O·π/8 (O clamped to -8..8),
/// wavelength lambda = 2 + F pixels (F clamped to 0..16), sigma = 0.56·lambda, gamma = 0.5, psi = 0, as
/// CV_32F. Kernel value at offset (x, y) from the centre (y down):
///   exp(−(x'² + γ²y'²)/(2σ²))·cos(2π·x'/λ), x' = x cosθ + y sinθ, y' = −x sinθ + y cosθ.
/// Filtering an impulse with it (cv::filter2D) reproduces this value at offset (x, y).
inline cv::Mat gabor_kernel(int orientation, int frequency, int width, int height) {
  const int o = clamp_int(orientation, -8, 8);
  const int f = clamp_int(frequency, 0, 16);
  const double theta = o * CV_PI / 8.0;
  const double lambda = 2.0 + f;
  return cv::getGaborKernel(cv::Size(width, height), 0.56 * lambda, theta, lambda, 0.5, 0.0, CV_32F);
}

/// gabor: a filtered with gabor_kernel(O, F, 11, 11) (cv::filter2D, BORDER_REFLECT_101), clamped to
/// ±kLimit.
inline cv::Mat gabor(const cv::Mat& a, int orientation, int frequency) {
  return detail::clamp(detail::filter(a, gabor_kernel(orientation, frequency, kGaborSize, kGaborSize)));
}

/// gabor2: a filtered with gabor_kernel(O, F, odd_size(P1), odd_size(P2)) (width from P1, height from P2;
/// detail::filter, i.e. cv::filter2D computed directly even for kernels above 129 taps,
/// BORDER_REFLECT_101), clamped to ±kLimit.
inline cv::Mat gabor2(const cv::Mat& a, int orientation, int frequency, int p1, int p2) {
  return detail::clamp(detail::filter(a, gabor_kernel(orientation, frequency, odd_size(p1), odd_size(p2))));
}

/// gaborDown: down-sample a by f = scale_factor(P0) (cv::resize INTER_AREA to down_size(size, f)), filter
/// with gabor_kernel(O, F, 11, 11), resize back to the exact original size (INTER_LINEAR), clamp to
/// ±kLimit. With f = 1 this is exactly gabor(a, O, F).
inline cv::Mat gaborDown(const cv::Mat& a, int orientation, int frequency, double p0) {
  const int f = scale_factor(p0);
  if (f == 1) return gabor(a, orientation, frequency);
  cv::Mat small, dst;
  cv::resize(a, small, down_size(a.size(), f), 0, 0, cv::INTER_AREA);
  const cv::Mat filtered = detail::filter(small, gabor_kernel(orientation, frequency, kGaborSize, kGaborSize));
  cv::resize(filtered, dst, a.size(), 0, 0, cv::INTER_LINEAR);
  return detail::clamp(std::move(dst));
}

// ---------------------------------------------------------------------------------------------------------
// Whole-image statistics (table A.2)
// ---------------------------------------------------------------------------------------------------------

/// minValue: every pixel is the minimum of a.
inline cv::Mat minValue(const cv::Mat& a) {
  float mn = 0.0f, mx = 0.0f;
  detail::min_max(a, mn, mx);
  return detail::filled(a, mn);
}

/// maxValue: every pixel is the maximum of a.
inline cv::Mat maxValue(const cv::Mat& a) {
  float mn = 0.0f, mx = 0.0f;
  detail::min_max(a, mn, mx);
  return detail::filled(a, mx);
}

/// avgValue: every pixel is the mean of a (accumulated in double, rounded to float).
inline cv::Mat avgValue(const cv::Mat& a) { return detail::filled(a, static_cast<float>(cv::mean(a)[0])); }

// ---------------------------------------------------------------------------------------------------------
// Scale, morphology, edges (table A.3)
// ---------------------------------------------------------------------------------------------------------

/// reScale: down-sample by f = scale_factor(P0) (cv::resize INTER_AREA to down_size(size, f)) and back up
/// to the exact original size (INTER_LINEAR). f = 1 returns a copy.
inline cv::Mat reScale(const cv::Mat& a, double p0) {
  const int f = scale_factor(p0);
  if (f == 1) return a.clone();
  cv::Mat small, dst;
  cv::resize(a, small, down_size(a.size(), f), 0, 0, cv::INTER_AREA);
  cv::resize(small, dst, a.size(), 0, 0, cv::INTER_LINEAR);
  return dst;
}

/// localMin: minimum over the odd_size(P1)×odd_size(P2) rectangle around each pixel (cv::erode, MORPH_RECT;
/// pixels outside the image are ignored).
inline cv::Mat localMin(const cv::Mat& a, int p1, int p2) {
  cv::Mat dst;
  cv::erode(a, dst, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(odd_size(p1), odd_size(p2))));
  return dst;
}

/// localMax: maximum over the odd_size(P1)×odd_size(P2) rectangle around each pixel (cv::dilate,
/// MORPH_RECT; pixels outside the image are ignored).
inline cv::Mat localMax(const cv::Mat& a, int p1, int p2) {
  cv::Mat dst;
  cv::dilate(a, dst, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(odd_size(p1), odd_size(p2))));
  return dst;
}

/// localAvg: mean over the odd_size(P1)×odd_size(P2) box around each pixel (detail::box_mean,
/// BORDER_REFLECT_101).
inline cv::Mat localAvg(const cv::Mat& a, int p1, int p2) { return detail::box_mean(a, odd_size(p1), odd_size(p2)); }

/// erode: cv::erode with an odd_size(P1)×odd_size(P2) MORPH_ELLIPSE structuring element (pixels outside
/// the image are ignored).
inline cv::Mat erode(const cv::Mat& a, int p1, int p2) {
  cv::Mat dst;
  cv::erode(a, dst, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(odd_size(p1), odd_size(p2))));
  return dst;
}

/// dilate: cv::dilate with an odd_size(P1)×odd_size(P2) MORPH_ELLIPSE structuring element (pixels outside
/// the image are ignored).
inline cv::Mat dilate(const cv::Mat& a, int p1, int p2) {
  cv::Mat dst;
  cv::dilate(a, dst, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(odd_size(p1), odd_size(p2))));
  return dst;
}

/// canny: Canny edges of saturate8(a) (thresholds 50 and 150, aperture 3, L1 gradient); 255 on edge
/// pixels, 0 elsewhere.
inline cv::Mat canny(const cv::Mat& a) {
  cv::Mat edges, dst;
  cv::Canny(saturate8(a), edges, 50.0, 150.0, 3, false);
  edges.convertTo(dst, CV_32F);
  return dst;
}

}  // namespace cgpip::ops
