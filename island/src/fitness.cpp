#include "cgpip/island/fitness.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "cgpip/functions/ops.hpp"

namespace cgpip {

double Confusion::mcc() const {
  const double tp_ = static_cast<double>(tp), fp_ = static_cast<double>(fp);
  const double tn_ = static_cast<double>(tn), fn_ = static_cast<double>(fn);
  const double denominator = (tp_ + fp_) * (tp_ + fn_) * (tn_ + fp_) * (tn_ + fn_);
  if (denominator == 0.0) return 0.0;
  return (tp_ * tn_ - fp_ * fn_) / std::sqrt(denominator);
}

double Confusion::accuracy() const {
  return total() ? static_cast<double>(tp + tn) / static_cast<double>(total()) : 0.0;
}
double Confusion::precision() const { return tp + fp ? static_cast<double>(tp) / static_cast<double>(tp + fp) : 0.0; }
double Confusion::recall() const { return tp + fn ? static_cast<double>(tp) / static_cast<double>(tp + fn) : 0.0; }

namespace {

void check_pair(const cv::Mat& a, int type_a, const cv::Mat& mask) {
  if (a.type() != type_a || mask.type() != CV_8UC1 || a.size() != mask.size())
    throw std::invalid_argument("confusion: output and mask must have the same size (mask CV_8UC1)");
}

}  // namespace

Confusion confusion(const cv::Mat& output, const cv::Mat& mask, double threshold) {
  check_pair(output, CV_32FC1, mask);
  // Counted in one pass: this runs for every pixel of every training image of every offspring.
  std::uint64_t predicted = 0, hits = 0, foreground = 0;
  // Compared exactly as ops::binarize (and so generated code) compares.
  const float t = ops::threshold_float(threshold);
  const bool flat = output.isContinuous() && mask.isContinuous();
  const int rows = flat ? 1 : output.rows, cols = flat ? static_cast<int>(output.total()) : output.cols;
  for (int r = 0; r < rows; ++r) {
    const float* o = output.ptr<float>(r);
    const unsigned char* m = mask.ptr<unsigned char>(r);
    // Plain int32 lanes let the compiler vectorise the loop; a row holds far fewer than 2^31 pixels.
    std::int32_t p = 0, h = 0, f = 0;
    for (int c = 0; c < cols; ++c) {
      const std::int32_t pi = o[c] > t, mi = m[c] != 0;
      p += pi, h += pi & mi, f += mi;
    }
    predicted += static_cast<std::uint64_t>(p), hits += static_cast<std::uint64_t>(h),
        foreground += static_cast<std::uint64_t>(f);
  }
  Confusion c;
  c.tp = hits;
  c.fp = predicted - hits;
  c.fn = foreground - hits;
  c.tn = static_cast<std::uint64_t>(output.total()) - c.tp - c.fp - c.fn;
  return c;
}

CountingMask counting_mask(const cv::Mat& mask) {
  if (mask.type() != CV_8UC1) throw std::invalid_argument("counting mask: the mask must be CV_8UC1");
  CountingMask m;
  m.ones.create(mask.size(), CV_32SC1);
  for (int r = 0; r < mask.rows; ++r) {
    const unsigned char* in = mask.ptr<unsigned char>(r);
    std::int32_t* out = m.ones.ptr<std::int32_t>(r);
    for (int c = 0; c < mask.cols; ++c) out[c] = in[c] != 0;
  }
  m.foreground = static_cast<std::uint64_t>(cv::countNonZero(mask));
  return m;
}

Confusion confusion(const cv::Mat& output, const CountingMask& mask, double threshold) {
  if (output.type() != CV_32FC1 || !output.isContinuous() || output.size() != mask.ones.size())
    throw std::invalid_argument("confusion: output (continuous CV_32FC1) and mask must have the same size");
  const float t = ops::threshold_float(threshold);
  const float* o = output.ptr<float>();
  const std::int32_t* m = mask.ones.ptr<std::int32_t>();
  const auto n = static_cast<std::ptrdiff_t>(output.total());
  std::uint64_t predicted = 0, hits = 0;
  // Blocks of 2^20 pixels keep the int32 lanes from overflowing on any image.
  for (std::ptrdiff_t b = 0; b < n; b += std::ptrdiff_t{1} << 20) {
    const std::ptrdiff_t e = std::min(n, b + (std::ptrdiff_t{1} << 20));
    std::int32_t p = 0, h = 0;
    for (std::ptrdiff_t i = b; i < e; ++i) {
      const std::int32_t pi = o[i] > t;
      p += pi, h += pi & m[i];
    }
    predicted += static_cast<std::uint64_t>(p), hits += static_cast<std::uint64_t>(h);
  }
  Confusion c;
  c.tp = hits;
  c.fp = predicted - hits;
  c.fn = mask.foreground - hits;
  c.tn = static_cast<std::uint64_t>(n) - c.tp - c.fp - c.fn;
  return c;
}

double lowest_mcc_fitness(const Confusion& c, std::uint64_t foreground, std::uint64_t background) {
  const Confusion all_right{c.tp + foreground, c.fp, c.tn + background, c.fn};
  const Confusion all_wrong{c.tp, c.fp + background, c.tn, c.fn + foreground};
  return std::min(mcc_fitness(all_right), mcc_fitness(all_wrong));
}

Confusion confusion_of_masks(const cv::Mat& predicted, const cv::Mat& mask) {
  check_pair(predicted, CV_8UC1, mask);
  cv::Mat p = predicted != 0, m = mask != 0;
  Confusion c;
  c.tp = static_cast<std::uint64_t>(cv::countNonZero(p & m));
  const auto pp = static_cast<std::uint64_t>(cv::countNonZero(p));
  const auto mm = static_cast<std::uint64_t>(cv::countNonZero(m));
  c.fp = pp - c.tp;
  c.fn = mm - c.tp;
  c.tn = static_cast<std::uint64_t>(mask.total()) - c.tp - c.fp - c.fn;
  return c;
}

double absolute_error_sum(const cv::Mat& output, const cv::Mat& target8) {
  check_pair(output, CV_32FC1, target8);
  cv::Mat out8;
  output.convertTo(out8, CV_8U);  // rounds and saturates to 0..255
  return cv::norm(out8, target8, cv::NORM_L1);
}

}  // namespace cgpip
