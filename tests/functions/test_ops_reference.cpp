// Each function of cgpip::ops against an independent reference: a per-pixel formula with plain loops
// (in double precision), or a small image whose expected output is worked out by hand. The references
// never call OpenCV algorithms; OpenCV is only used as the image container.

#include <catch2/catch.hpp>

#include "functions/test_images.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cgpip/functions/ops.hpp"

namespace ops = cgpip::ops;
using cgpip::ops::kLimit;

using cgpip::test::constant_image;
using cgpip::test::random_image;

namespace {

constexpr double kPi = 3.14159265358979323846;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

// ---- images -----------------------------------------------------------------------------------------

cv::Mat filled(int rows, int cols, float v) {
  cv::Mat m(rows, cols, CV_32FC1);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m.at<float>(r, c) = v;
  return m;
}

cv::Mat impulse(int rows, int cols, int r0, int c0, float v) {
  cv::Mat m = filled(rows, cols, 0.0f);
  m.at<float>(r0, c0) = v;
  return m;
}

// A reference image: rows×cols doubles.
struct Ref {
  int rows = 0, cols = 0;
  std::vector<double> v;
  Ref(int r, int c) : rows(r), cols(c), v(static_cast<std::size_t>(r) * c, 0.0) {}
  double& operator()(int r, int c) { return v[static_cast<std::size_t>(r) * cols + c]; }
  double operator()(int r, int c) const { return v[static_cast<std::size_t>(r) * cols + c]; }
};

Ref to_ref(const cv::Mat& m) {
  Ref out(m.rows, m.cols);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) out(r, c) = m.at<float>(r, c);
  return out;
}

template <class F>
Ref make_ref(int rows, int cols, F f) {
  Ref out(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) out(r, c) = f(r, c);
  return out;
}

double clampd(double v) { return std::min(std::max(v, -double(kLimit)), double(kLimit)); }

// Checks got against want pixel by pixel: |got − want| <= abs_tol + rel_tol·|want|.
void check_image(const cv::Mat& got, const Ref& want, double abs_tol, double rel_tol = 0.0) {
  REQUIRE(got.type() == CV_32FC1);
  REQUIRE(got.rows == want.rows);
  REQUIRE(got.cols == want.cols);
  int bad = 0, br = -1, bc = -1;
  double worst = 0.0;
  for (int r = 0; r < want.rows; ++r) {
    for (int c = 0; c < want.cols; ++c) {
      const double g = got.at<float>(r, c), w = want(r, c);
      const double err = std::abs(g - w);
      if (!(err <= abs_tol + rel_tol * std::abs(w))) {
        if (bad == 0 || err > worst) {
          worst = err;
          br = r;
          bc = c;
        }
        ++bad;
      }
    }
  }
  std::ostringstream msg;
  if (bad) {
    msg.precision(10);
    msg << bad << " of " << want.rows * want.cols << " pixels differ; worst at (" << br << ", " << bc << "): got "
        << got.at<float>(br, bc) << ", want " << want(br, bc);
  }
  INFO(msg.str());
  CHECK(bad == 0);
}

// ---- border rules and small reference algorithms ---------------------------------------------------------

// gfedcb|abcdefgh|gfedcba, repeated as often as needed.
int reflect101(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * (n - 1) - i;
  return i;
}

int replicate(int i, int n) { return std::min(std::max(i, 0), n - 1); }

// Correlation with a kh×kw kernel (row-major), anchor at the centre, reflect-101 border.
Ref correlate(const Ref& in, const std::vector<double>& k, int kw, int kh) {
  Ref out(in.rows, in.cols);
  for (int r = 0; r < in.rows; ++r)
    for (int c = 0; c < in.cols; ++c) {
      double s = 0.0;
      for (int i = 0; i < kh; ++i)
        for (int j = 0; j < kw; ++j)
          s += k[i * kw + j] * in(reflect101(r + i - kh / 2, in.rows), reflect101(c + j - kw / 2, in.cols));
      out(r, c) = s;
    }
  return out;
}

std::vector<double> outer(const std::vector<double>& ky, const std::vector<double>& kx) {
  std::vector<double> k;
  for (double y : ky)
    for (double x : kx) k.push_back(y * x);
  return k;
}

double sum_abs(const std::vector<double>& k) {
  double s = 0.0;
  for (double v : k) s += std::abs(v);
  return s;
}

// Normalised sampled Gaussian of size n; sigma from the size as OpenCV documents it.
std::vector<double> gaussian(int n) {
  const double sigma = 0.3 * ((n - 1) * 0.5 - 1) + 0.8;
  std::vector<double> g(n);
  double s = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = i - n / 2;
    g[i] = std::exp(-x * x / (2 * sigma * sigma));
    s += g[i];
  }
  for (double& v : g) v /= s;
  return g;
}

std::vector<double> box_kernel(int w, int h) { return std::vector<double>(w * h, 1.0 / (w * h)); }

// The Gabor function of the spec at offset (x, y) from the centre, y pointing down.
double gabor_value(double x, double y, double theta, double lambda) {
  const double sigma = 0.56 * lambda, gamma = 0.5;
  const double xr = x * std::cos(theta) + y * std::sin(theta);
  const double yr = -x * std::sin(theta) + y * std::cos(theta);
  return std::exp(-(xr * xr + gamma * gamma * yr * yr) / (2 * sigma * sigma)) * std::cos(2 * kPi * xr / lambda);
}

// Gene sanitising, written from CGP-IP.md: orientation clamped to -8..8, frequency to 0..16.
std::vector<double> gabor_kernel_ref(int orientation, int frequency, int kw, int kh) {
  const int o = std::min(std::max(orientation, -8), 8), f = std::min(std::max(frequency, 0), 16);
  const double theta = o * kPi / 8, lambda = 2.0 + f;
  std::vector<double> k(kw * kh);
  for (int i = 0; i < kh; ++i)
    for (int j = 0; j < kw; ++j) k[i * kw + j] = gabor_value(j - kw / 2, i - kh / 2, theta, lambda);
  return k;
}

// Area averaging down to dw×dh: each output pixel is the mean of the input over its footprint
// [X·sx, (X+1)·sx) × [Y·sy, (Y+1)·sy), partial pixels weighted by their overlap.
Ref area_down(const Ref& in, int dw, int dh) {
  const double sx = double(in.cols) / dw, sy = double(in.rows) / dh;
  auto overlap = [](double a0, double a1, double b0, double b1) {
    return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
  };
  Ref out(dh, dw);
  for (int Y = 0; Y < dh; ++Y)
    for (int X = 0; X < dw; ++X) {
      double s = 0.0;
      for (int y = 0; y < in.rows; ++y) {
        const double wy = overlap(y, y + 1, Y * sy, (Y + 1) * sy);
        if (wy <= 0) continue;
        for (int x = 0; x < in.cols; ++x) s += wy * overlap(x, x + 1, X * sx, (X + 1) * sx) * in(y, x);
      }
      out(Y, X) = s / (sx * sy);
    }
  return out;
}

// Bilinear up-sampling to w×h with pixel centres aligned ((x + 0.5)·scale − 0.5), sample positions
// clamped to the input.
Ref linear_up(const Ref& in, int w, int h) {
  auto coord = [](int d, int n_in, int n_out, int& i0, double& a) {
    double t = (d + 0.5) * double(n_in) / n_out - 0.5;
    t = std::min(std::max(t, 0.0), double(n_in - 1));
    i0 = static_cast<int>(std::floor(t));
    a = t - i0;
    if (i0 >= n_in - 1) {
      i0 = n_in - 1;
      a = 0.0;
    }
  };
  Ref out(h, w);
  for (int y = 0; y < h; ++y) {
    int y0;
    double ay;
    coord(y, in.rows, h, y0, ay);
    const int y1 = std::min(y0 + 1, in.rows - 1);
    for (int x = 0; x < w; ++x) {
      int x0;
      double ax;
      coord(x, in.cols, w, x0, ax);
      const int x1 = std::min(x0 + 1, in.cols - 1);
      out(y, x) = (1 - ay) * ((1 - ax) * in(y0, x0) + ax * in(y0, x1)) + ay * ((1 - ax) * in(y1, x0) + ax * in(y1, x1));
    }
  }
  return out;
}

// Scale factor and down-sampled size, from the spec.
int factor_ref(double p0) { return 1 + std::min(7, static_cast<int>(std::min(std::abs(p0), 1000.0)) / 32); }
int ceil_div(int a, int f) { return std::max(1, (a + f - 1) / f); }

// Neighbourhood size, from CGP-IP.md: |p| clamped to 16, forced odd, at least 3.
int size_ref(int p) {
  const long long a = std::min<long long>(std::llabs(static_cast<long long>(p)), 16);
  return std::max<int>(3, static_cast<int>(a) | 1);
}

// Row i of a w×h digital ellipse covers columns w/2 ± round((w/2)·sqrt(1 − dy²/r²)), dy = i − r, r = h/2.
std::vector<std::vector<bool>> ellipse_mask(int w, int h) {
  const int r = h / 2, c = w / 2;
  std::vector<std::vector<bool>> m(h, std::vector<bool>(w, false));
  for (int i = 0; i < h; ++i) {
    const int dy = i - r;
    const int dx = static_cast<int>(std::lround(c * std::sqrt(double(r * r - dy * dy) / (r * r))));
    for (int j = std::max(c - dx, 0); j < std::min(c + dx + 1, w); ++j) m[i][j] = true;
  }
  return m;
}

// Minimum (or maximum) over the masked window around each pixel; pixels outside the image are ignored.
Ref morph_ref(const Ref& in, const std::vector<std::vector<bool>>& mask, bool take_min) {
  const int h = static_cast<int>(mask.size()), w = static_cast<int>(mask[0].size());
  Ref out(in.rows, in.cols);
  for (int r = 0; r < in.rows; ++r)
    for (int c = 0; c < in.cols; ++c) {
      double best = take_min ? kInf : -kInf;
      for (int i = 0; i < h; ++i)
        for (int j = 0; j < w; ++j) {
          const int y = r + i - h / 2, x = c + j - w / 2;
          if (!mask[i][j] || y < 0 || y >= in.rows || x < 0 || x >= in.cols) continue;
          best = take_min ? std::min(best, in(y, x)) : std::max(best, in(y, x));
        }
      out(r, c) = best;
    }
  return out;
}

std::vector<std::vector<bool>> rect_mask(int w, int h) {
  return std::vector<std::vector<bool>>(h, std::vector<bool>(w, true));
}

}  // namespace

// =========================================================================================================
// Sanitising helpers
// =========================================================================================================

TEST_CASE("odd_size: |p| forced odd, at least 3, at most 17", "[functions][reference]") {
  CHECK(ops::odd_size(0) == 3);
  CHECK(ops::odd_size(1) == 3);
  CHECK(ops::odd_size(-1) == 3);
  CHECK(ops::odd_size(2) == 3);
  CHECK(ops::odd_size(3) == 3);
  CHECK(ops::odd_size(4) == 5);
  CHECK(ops::odd_size(-4) == 5);
  CHECK(ops::odd_size(5) == 5);
  CHECK(ops::odd_size(10) == 11);
  CHECK(ops::odd_size(-15) == 15);
  CHECK(ops::odd_size(16) == 17);
  CHECK(ops::odd_size(-16) == 17);
  CHECK(ops::odd_size(17) == 17);
  CHECK(ops::odd_size(1000) == 17);
  CHECK(ops::odd_size(INT_MAX) == 17);
  CHECK(ops::odd_size(INT_MIN) == 17);
  for (int p = -40; p <= 40; ++p) {
    INFO(p);
    CHECK(ops::odd_size(p) == size_ref(p));
  }
}

TEST_CASE("scale_factor: 1 + min(7, int(|p0|) / 32)", "[functions][reference]") {
  CHECK(ops::scale_factor(0.0) == 1);
  CHECK(ops::scale_factor(31.99) == 1);
  CHECK(ops::scale_factor(-31.99) == 1);
  CHECK(ops::scale_factor(32.0) == 2);
  CHECK(ops::scale_factor(-32.0) == 2);
  CHECK(ops::scale_factor(63.9) == 2);
  CHECK(ops::scale_factor(64.0) == 3);
  CHECK(ops::scale_factor(223.9) == 7);
  CHECK(ops::scale_factor(224.0) == 8);
  CHECK(ops::scale_factor(255.0) == 8);
  CHECK(ops::scale_factor(-255.0) == 8);
  CHECK(ops::scale_factor(1e9) == 8);
  CHECK(ops::scale_factor(kInf) == 8);
  CHECK(ops::scale_factor(-kInf) == 8);
  CHECK(ops::scale_factor(kNaN) == 1);
  for (double p = -300.0; p <= 300.0; p += 0.75) {
    INFO(p);
    CHECK(ops::scale_factor(p) == factor_ref(p));
  }
}

TEST_CASE("binarize and saturate8", "[functions][reference]") {
  cv::Mat out(1, 8, CV_32FC1);
  const float vals[8] = {-5.0f, 0.0f, 99.9f, 100.0f, std::nextafter(100.0f, 200.0f), 254.5f, 300.0f, 128.5f};
  for (int i = 0; i < 8; ++i) out.at<float>(0, i) = vals[i];

  for (double t : {100.0, 99.95, 0.0, -10.0, 1000.0, 100.3}) {
    INFO("threshold " << t);
    const cv::Mat m = ops::binarize(out, t, false);
    const cv::Mat inv = ops::binarize(out, t, true);
    REQUIRE(m.type() == CV_8UC1);
    REQUIRE(inv.type() == CV_8UC1);
    REQUIRE(m.size() == out.size());
    for (int i = 0; i < 8; ++i) {
      INFO("pixel " << vals[i]);
      CHECK(int(m.at<uchar>(0, i)) == (double(vals[i]) > t ? 255 : 0));
      CHECK(int(inv.at<uchar>(0, i)) == (double(vals[i]) <= t ? 255 : 0));
    }
  }
  // A threshold that is not a float: 100.00000000001 lies between 100 and the next float.
  const cv::Mat m = ops::binarize(out, 100.00000000001, false);
  CHECK(int(m.at<uchar>(0, 3)) == 0);
  CHECK(int(m.at<uchar>(0, 4)) == 255);

  const cv::Mat s = ops::saturate8(out);
  REQUIRE(s.type() == CV_8UC1);
  const int expected[8] = {0, 0, 100, 100, 100, 254 /* 254.5 ties to even */, 255, 128};
  for (int i = 0; i < 8; ++i) {
    INFO("pixel " << vals[i]);
    CHECK(int(s.at<uchar>(0, i)) == expected[i]);
  }
}

// =========================================================================================================
// Arithmetic
// =========================================================================================================

TEST_CASE("two-input arithmetic against per-pixel formulas", "[functions][reference]") {
  std::mt19937 rng(1);
  struct Pair {
    cv::Mat a, b;
  };
  std::vector<Pair> pairs = {
      {random_image(rng, 29, 37, 0, 255), random_image(rng, 29, 37, 0, 255)},
      {random_image(rng, 29, 37, -kLimit, kLimit), random_image(rng, 29, 37, -kLimit, kLimit)},
      {filled(3, 4, kLimit), filled(3, 4, kLimit)},
      {filled(3, 4, kLimit), filled(3, 4, -kLimit)},
  };
  for (const auto& [a, b] : pairs) {
    const Ref A = to_ref(a), B = to_ref(b);
    const int R = a.rows, C = a.cols;
    check_image(ops::add(a, b), make_ref(R, C, [&](int r, int c) { return clampd(A(r, c) + B(r, c)); }), 1e-6, 1e-6);
    check_image(ops::sub(a, b), make_ref(R, C, [&](int r, int c) { return clampd(A(r, c) - B(r, c)); }), 1e-6, 1e-6);
    check_image(ops::mul(a, b), make_ref(R, C, [&](int r, int c) { return clampd(A(r, c) * B(r, c)); }), 1e-6, 1e-6);
    check_image(ops::absDiff(a, b), make_ref(R, C, [&](int r, int c) { return clampd(std::abs(A(r, c) - B(r, c))); }),
                1e-6, 1e-6);
    check_image(ops::avg(a, b), make_ref(R, C, [&](int r, int c) { return (A(r, c) + B(r, c)) / 2; }), 1e-6, 1e-6);
    check_image(ops::max(a, b), make_ref(R, C, [&](int r, int c) { return std::max(A(r, c), B(r, c)); }), 0.0);
    check_image(ops::min(a, b), make_ref(R, C, [&](int r, int c) { return std::min(A(r, c), B(r, c)); }), 0.0);
  }
}

TEST_CASE("const: every pixel P0, NaN -> 0, clamped to +-kLimit", "[functions][reference]") {
  const cv::Mat like = filled(5, 7, 42.0f);
  const std::vector<std::pair<double, double>> cases = {
      {0.0, 0.0},      {12.5, 12.5}, {-255.0, -255.0}, {255.0, 255.0},   {3e6, kLimit},
      {-3e6, -kLimit}, {kNaN, 0.0},  {kInf, kLimit},   {-kInf, -kLimit}, {0.1, double(0.1f)}};
  for (const auto& [p0, want] : cases) {
    INFO("p0 " << p0);
    check_image(ops::constant(like, p0), make_ref(5, 7, [&](int, int) { return want; }), 0.0);
  }
  CHECK(ops::constant(filled(1, 1, 0), 7.0).size() == cv::Size(1, 1));
}

TEST_CASE("addc, subc, mulc against per-pixel formulas", "[functions][reference]") {
  std::mt19937 rng(2);
  for (const cv::Mat& a : {random_image(rng, 17, 23, 0, 255), random_image(rng, 17, 23, -kLimit, kLimit)}) {
    const Ref A = to_ref(a);
    for (double p0 : {-255.0, -3.7, 0.0, 100.25, 255.0, 5e6, -5e6, kNaN}) {
      INFO("p0 " << p0);
      const double c = std::isnan(p0) ? 0.0 : clampd(p0);
      check_image(ops::addc(a, p0), make_ref(a.rows, a.cols, [&](int r, int k) { return clampd(A(r, k) + c); }), 1e-4,
                  1e-6);
      check_image(ops::subc(a, p0), make_ref(a.rows, a.cols, [&](int r, int k) { return clampd(A(r, k) - c); }), 1e-4,
                  1e-6);
      check_image(ops::mulc(a, p0), make_ref(a.rows, a.cols, [&](int r, int k) { return clampd(A(r, k) * c); }), 1e-4,
                  1e-6);
    }
  }
}

TEST_CASE("log, exp, sqrt against per-pixel formulas", "[functions][reference]") {
  std::mt19937 rng(3);
  for (const cv::Mat& a : {random_image(rng, 15, 21, -255, 255), random_image(rng, 15, 21, -kLimit, kLimit),
                           random_image(rng, 15, 21, -1e-3f, 1e-3f)}) {
    const Ref A = to_ref(a);
    check_image(ops::log(a), make_ref(a.rows, a.cols, [&](int r, int c) { return std::log1p(std::abs(A(r, c))); }),
                1e-6, 1e-5);
    check_image(ops::sqrt(a), make_ref(a.rows, a.cols, [&](int r, int c) { return std::sqrt(std::abs(A(r, c))); }),
                1e-6, 1e-5);
  }
  // exp below the cap, compared tightly.
  const cv::Mat e = random_image(rng, 15, 21, -60.0f, 13.0f);
  const Ref E = to_ref(e);
  check_image(ops::exp(e), make_ref(e.rows, e.cols, [&](int r, int c) { return std::exp(E(r, c)); }), 1e-30, 1e-5);
  // Above ln(kLimit) the result is kLimit (ln kLimit is rounded down a little, so allow 2e-5 relative).
  const cv::Mat big = random_image(rng, 9, 9, 13.8156f, 1e6f);
  const cv::Mat out = ops::exp(big);
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c) {
      CHECK(out.at<float>(r, c) <= kLimit);
      CHECK(out.at<float>(r, c) >= kLimit * (1 - 2e-5));
    }
  // Exactly at the boundary.
  const cv::Mat at_cap = ops::exp(filled(1, 1, static_cast<float>(std::log(1e6))));
  CHECK(at_cap.at<float>(0, 0) <= kLimit);
  CHECK(at_cap.at<float>(0, 0) >= kLimit * (1 - 2e-5));
}

// =========================================================================================================
// Thresholds and normalising
// =========================================================================================================

TEST_CASE("threshold: 255 where x > P0 (exactly), else 0", "[functions][reference]") {
  std::mt19937 rng(4);
  for (double p0 : {100.3, 64.0, -0.5, 0.0, 255.0, -255.0, 17.125, kNaN, 1e300, -1e300}) {
    INFO("p0 " << p0);
    const double t = std::isnan(p0) ? 0.0 : p0;
    cv::Mat a = random_image(rng, 9, 13, -300, 300);
    // Pixels right at the threshold.
    if (std::abs(t) < 1e6) {
      const float f = static_cast<float>(t);
      a.at<float>(0, 0) = f;
      a.at<float>(0, 1) = std::nextafter(f, 1e9f);
      a.at<float>(0, 2) = std::nextafter(f, -1e9f);
    }
    const Ref A = to_ref(a);
    check_image(ops::threshold(a, p0),
                make_ref(a.rows, a.cols, [&](int r, int c) { return A(r, c) > t ? 255.0 : 0.0; }), 0.0);
  }
}

TEST_CASE("thresholdbw: 255 where x > 64, else 0", "[functions][reference]") {
  std::mt19937 rng(5);
  cv::Mat a = random_image(rng, 11, 12, 0, 128);
  a.at<float>(0, 0) = 64.0f;
  a.at<float>(0, 1) = std::nextafter(64.0f, 100.0f);
  a.at<float>(0, 2) = std::nextafter(64.0f, 0.0f);
  const Ref A = to_ref(a);
  check_image(ops::thresholdbw(a), make_ref(a.rows, a.cols, [&](int r, int c) { return A(r, c) > 64 ? 255.0 : 0.0; }),
              0.0);
}

TEST_CASE("normalize: min-max to 0..255, constant image gives 0", "[functions][reference]") {
  std::mt19937 rng(6);
  auto check_norm = [](const cv::Mat& a) {
    const Ref A = to_ref(a);
    double mn = kInf, mx = -kInf;
    for (double v : A.v) {
      mn = std::min(mn, v);
      mx = std::max(mx, v);
    }
    check_image(ops::normalize(a),
                make_ref(a.rows, a.cols, [&](int r, int c) { return 255 * (A(r, c) - mn) / (mx - mn); }), 1e-3);
  };
  check_norm(random_image(rng, 19, 14, -1000, 3000));
  check_norm(random_image(rng, 19, 14, -kLimit, kLimit));
  // A huge offset with a small spread: no cancellation.
  check_norm(random_image(rng, 19, 14, 999990.0f, 1000000.0f));
  check_norm(random_image(rng, 19, 14, -1000000.0f, -999999.0f));
  check_image(ops::normalize(filled(6, 5, 77.0f)), make_ref(6, 5, [](int, int) { return 0.0; }), 0.0);
  check_image(ops::normalize(filled(1, 1, -kLimit)), make_ref(1, 1, [](int, int) { return 0.0; }), 0.0);
  // Output never leaves 0..255.
  const cv::Mat n = ops::normalize(random_image(rng, 50, 50, -kLimit, kLimit));
  double lo, hi;
  cv::minMaxLoc(n, &lo, &hi);
  CHECK(lo == 0.0);
  CHECK(hi <= 255.0);
  CHECK(hi >= 255.0 - 1e-4);
}

TEST_CASE("minc and maxc: min/max with P0", "[functions][reference]") {
  std::mt19937 rng(7);
  const cv::Mat a = random_image(rng, 13, 10, -300, 300);
  const Ref A = to_ref(a);
  for (double p0 : {-255.0, -12.0, 0.0, 99.5, 255.0, 1e7, -1e7, kNaN}) {
    INFO("p0 " << p0);
    const double c = std::isnan(p0) ? 0.0 : double(static_cast<float>(clampd(p0)));
    check_image(ops::minc(a, p0), make_ref(a.rows, a.cols, [&](int r, int k) { return std::min(A(r, k), c); }), 0.0);
    check_image(ops::maxc(a, p0), make_ref(a.rows, a.cols, [&](int r, int k) { return std::max(A(r, k), c); }), 0.0);
  }
}

TEST_CASE("localNormalize: 128 + 64(x - mean)/(stddev + 1) over the box", "[functions][reference]") {
  std::mt19937 rng(8);
  const cv::Mat a = random_image(rng, 26, 33, 0, 255);
  const Ref A = to_ref(a);
  for (auto [p1, p2] : {std::pair{0, 0}, {5, -2}, {6, 6}, {-7, 12}, {16, 16}, {-1000, 3}}) {
    const int w = size_ref(p1), h = size_ref(p2);
    INFO("P1 " << p1 << " P2 " << p2 << " -> " << w << "x" << h);
    const Ref want = make_ref(a.rows, a.cols, [&](int r, int c) {
      std::vector<double> win;
      for (int i = 0; i < h; ++i)
        for (int j = 0; j < w; ++j)
          win.push_back(A(reflect101(r + i - h / 2, a.rows), reflect101(c + j - w / 2, a.cols)));
      double mean = 0.0;
      for (double v : win) mean += v;
      mean /= win.size();
      double var = 0.0;
      for (double v : win) var += (v - mean) * (v - mean);
      var /= win.size();
      return clampd(128 + 64 * (A(r, c) - mean) / (std::sqrt(var) + 1));
    });
    check_image(ops::localNormalize(a, p1, p2), want, 2e-3, 1e-5);
  }
  // A flat image has zero deviation everywhere: the result is 128.
  check_image(ops::localNormalize(filled(9, 9, 200.0f), 4, 4), make_ref(9, 9, [](int, int) { return 128.0; }), 1e-3);
}

// =========================================================================================================
// Filters
// =========================================================================================================

TEST_CASE("laplace: a 5x5 impulse, worked out by hand, and a random image", "[functions][reference]") {
  // Kernel [2 0 2; 0 -8 0; 2 0 2]: the centre gets -8, the diagonal neighbours 2, the rest 0.
  const cv::Mat out = ops::laplace(impulse(5, 5, 2, 2, 1.0f));
  const double want[5][5] = {{0, 0, 0, 0, 0}, {0, 2, 0, 2, 0}, {0, 0, -8, 0, 0}, {0, 2, 0, 2, 0}, {0, 0, 0, 0, 0}};
  check_image(out, make_ref(5, 5, [&](int r, int c) { return want[r][c]; }), 1e-6);

  // Clamped: an impulse of kLimit gives -8·kLimit at the centre and 2·kLimit on the diagonals.
  const cv::Mat big = ops::laplace(impulse(5, 5, 2, 2, kLimit));
  check_image(big, make_ref(5, 5, [&](int r, int c) { return clampd(want[r][c] * kLimit); }), 0.0);

  std::mt19937 rng(9);
  const cv::Mat a = random_image(rng, 14, 19, 0, 255);
  const std::vector<double> k = {2, 0, 2, 0, -8, 0, 2, 0, 2};
  check_image(ops::laplace(a), correlate(to_ref(a), k, 3, 3), 1e-3);
}

TEST_CASE("gauss: a 9x9 impulse gives the 5x5 sampled Gaussian with sigma 1.1", "[functions][reference]") {
  const double sigma = 1.1;
  double g[5], s = 0;
  for (int i = 0; i < 5; ++i) s += g[i] = std::exp(-(i - 2.0) * (i - 2.0) / (2 * sigma * sigma));
  for (double& v : g) v /= s;
  const cv::Mat out = ops::gauss(impulse(9, 9, 4, 4, 1.0f));
  check_image(out,
              make_ref(9, 9,
                       [&](int r, int c) {
                         return (std::abs(r - 4) <= 2 && std::abs(c - 4) <= 2) ? g[r - 2] * g[c - 2] : 0.0;
                       }),
              1e-6);
  std::mt19937 rng(10);
  const cv::Mat a = random_image(rng, 12, 15, 0, 255);
  check_image(ops::gauss(a), correlate(to_ref(a), outer(gaussian(5), gaussian(5)), 5, 5), 1e-3);
}

TEST_CASE("gauss2: Gaussian of odd_size(P1) x odd_size(P2)", "[functions][reference]") {
  std::mt19937 rng(11);
  const cv::Mat a = random_image(rng, 27, 30, 0, 255);
  const Ref A = to_ref(a);
  for (auto [p1, p2] : {std::pair{0, 0}, {-4, 7}, {16, -13}, {1000, -1000}, {2, 3}, {9, 1}}) {
    const int w = size_ref(p1), h = size_ref(p2);
    INFO("P1 " << p1 << " P2 " << p2 << " -> " << w << "x" << h);
    check_image(ops::gauss2(a, p1, p2), correlate(A, outer(gaussian(h), gaussian(w)), w, h), 1e-3);
  }
  // An image smaller than the kernel (reflect-101 applies repeatedly).
  const cv::Mat tiny = random_image(rng, 2, 3, 0, 255);
  check_image(ops::gauss2(tiny, 16, 16), correlate(to_ref(tiny), outer(gaussian(17), gaussian(17)), 17, 17), 1e-3);
}

TEST_CASE("sobelx and sobely: a 5x5 impulse, worked out by hand", "[functions][reference]") {
  // d/dx is positive left of the impulse (intensity rises to the right) and negative right of it.
  const double wx[5][5] = {{0, 0, 0, 0, 0}, {0, 1, 0, -1, 0}, {0, 2, 0, -2, 0}, {0, 1, 0, -1, 0}, {0, 0, 0, 0, 0}};
  check_image(ops::sobelx(impulse(5, 5, 2, 2, 1.0f)), make_ref(5, 5, [&](int r, int c) { return wx[r][c]; }), 1e-6);
  // d/dy is positive above the impulse and negative below it.
  check_image(ops::sobely(impulse(5, 5, 2, 2, 1.0f)), make_ref(5, 5, [&](int r, int c) { return wx[c][r]; }), 1e-6);
  // Clamped.
  check_image(ops::sobelx(impulse(5, 5, 2, 2, kLimit)),
              make_ref(5, 5, [&](int r, int c) { return clampd(wx[r][c] * kLimit); }), 0.0);
}

TEST_CASE("sobel: orders |P1| mod 3 and |P2| mod 3, both 0 -> dx 1", "[functions][reference]") {
  const std::vector<double> d[3] = {{1, 2, 1}, {-1, 0, 1}, {1, -2, 1}};
  std::mt19937 rng(12);
  const cv::Mat a = random_image(rng, 16, 13, 0, 255);
  const Ref A = to_ref(a);
  const std::vector<std::pair<int, int>> genes = {{1, 0},  {0, 1}, {2, 0}, {0, 2},       {1, 1},         {2, 2},
                                                  {-5, 4}, {3, 3}, {0, 0}, {INT_MIN, 7}, {-16, INT_MAX}, {16, -11}};
  for (auto [p1, p2] : genes) {
    int dx = static_cast<int>(std::llabs(static_cast<long long>(p1)) % 3);
    const int dy = static_cast<int>(std::llabs(static_cast<long long>(p2)) % 3);
    if (dx == 0 && dy == 0) dx = 1;
    INFO("P1 " << p1 << " P2 " << p2 << " -> dx " << dx << " dy " << dy);
    check_image(ops::sobel(a, p1, p2), correlate(A, outer(d[dy], d[dx]), 3, 3), 2e-3);
  }
}

TEST_CASE("smoothMedian: 3x3 or 5x5 median with replicated edges", "[functions][reference]") {
  std::mt19937 rng(13);
  const cv::Mat a = random_image(rng, 14, 17, 0, 255);
  const Ref A = to_ref(a);
  for (int p1 : {0, 3, -3, 4, -4, 16, 1000, INT_MIN}) {
    const int k = (p1 >= 4 || p1 <= -4) ? 5 : 3;
    INFO("P1 " << p1 << " -> " << k);
    const Ref want = make_ref(a.rows, a.cols, [&](int r, int c) {
      std::vector<double> win;
      for (int i = -k / 2; i <= k / 2; ++i)
        for (int j = -k / 2; j <= k / 2; ++j) win.push_back(A(replicate(r + i, a.rows), replicate(c + j, a.cols)));
      std::nth_element(win.begin(), win.begin() + win.size() / 2, win.end());
      return win[win.size() / 2];
    });
    check_image(ops::smoothMedian(a, p1), want, 0.0);
  }
}

TEST_CASE("smoothBilateral: d 5 (disc of radius 2), sigmaColor 25, sigmaSpace 5", "[functions][reference]") {
  std::mt19937 rng(14);
  cv::Mat a = random_image(rng, 18, 21, 0, 255);
  for (int r = 0; r < 9; ++r)
    for (int c = 0; c < 10; ++c) a.at<float>(r, c) = 30.0f + (r + c) % 3;  // a nearly flat patch
  // The filter runs on the input rounded to 8 bit and its result is rounded again.
  const Ref A = to_ref(a);
  auto a8 = [&](int r, int c) { return std::clamp(std::nearbyint(A(r, c)), 0.0, 255.0); };
  const Ref want = make_ref(a.rows, a.cols, [&](int r, int c) {
    double s = 0.0, ws = 0.0;
    for (int i = -2; i <= 2; ++i)
      for (int j = -2; j <= 2; ++j) {
        if (i * i + j * j > 4) continue;
        const double v = a8(reflect101(r + i, a.rows), reflect101(c + j, a.cols));
        const double d = v - a8(r, c);
        const double w = std::exp(-(i * i + j * j) / (2.0 * 5 * 5)) * std::exp(-d * d / (2.0 * 25 * 25));
        s += w * v;
        ws += w;
      }
    return s / ws;
  });
  check_image(ops::smoothBilateral(a), want, 0.51, 0.0);
  // A constant image keeps its (rounded) value; values outside 0..255 saturate.
  check_image(ops::smoothBilateral(filled(7, 6, 9.5f)), make_ref(7, 6, [](int, int) { return 10.0; }), 0.0);
  check_image(ops::smoothBilateral(filled(7, 6, -40.0f)), make_ref(7, 6, [](int, int) { return 0.0; }), 0.0);
}

TEST_CASE("smoothBlur: 5x5 box mean", "[functions][reference]") {
  // An impulse of 25 spreads to 1 over the 5x5 square around it.
  check_image(ops::smoothBlur(impulse(9, 9, 4, 4, 25.0f)),
              make_ref(9, 9, [](int r, int c) { return (std::abs(r - 4) <= 2 && std::abs(c - 4) <= 2) ? 1.0 : 0.0; }),
              1e-5);
  std::mt19937 rng(15);
  const cv::Mat a = random_image(rng, 12, 16, 0, 255);
  check_image(ops::smoothBlur(a), correlate(to_ref(a), box_kernel(5, 5), 5, 5), 1e-3);
}

TEST_CASE("unsharpen: 2x - gauss(x), clamped", "[functions][reference]") {
  std::mt19937 rng(16);
  for (const cv::Mat& a : {random_image(rng, 13, 18, 0, 255), impulse(9, 9, 4, 4, kLimit)}) {
    const Ref A = to_ref(a);
    const Ref g = correlate(A, outer(gaussian(5), gaussian(5)), 5, 5);
    check_image(ops::unsharpen(a),
                make_ref(a.rows, a.cols, [&](int r, int c) { return clampd(2 * A(r, c) - g(r, c)); }), 2e-3, 1e-6);
  }
}

// =========================================================================================================
// Circular shifts
// =========================================================================================================

TEST_CASE("shifts wrap around, by any amount", "[functions][reference]") {
  std::mt19937 rng(17);
  auto mod = [](long long a, long long n) { return static_cast<int>(((a % n) + n) % n); };
  for (cv::Size s : {cv::Size(7, 5), cv::Size(1, 1), cv::Size(3, 2), cv::Size(2, 3), cv::Size(320, 240)}) {
    const cv::Mat a = random_image(rng, s.height, s.width, 0, 255);
    const Ref A = to_ref(a);
    auto shifted = [&](long long dx, long long dy) {
      return make_ref(a.rows, a.cols, [&](int r, int c) { return A(mod(r - dy, a.rows), mod(c - dx, a.cols)); });
    };
    INFO("size " << s.width << "x" << s.height);
    check_image(ops::shiftDown(a), shifted(0, 1), 0.0);
    check_image(ops::shiftUp(a), shifted(0, -1), 0.0);
    check_image(ops::shiftLeft(a), shifted(-1, 0), 0.0);
    check_image(ops::shiftRight(a), shifted(1, 0), 0.0);
    for (int d : {0, 1, -1, 2, -3, 5, 7, -7, 16, -16, 1000, -1001, INT_MAX, INT_MIN}) {
      INFO("shift " << d);
      check_image(ops::shiftX(a, d), shifted(d, 0), 0.0);
      check_image(ops::shiftY(a, d), shifted(0, d), 0.0);
      check_image(ops::shiftXY(a, d, -2 * (d / 3) + 1), shifted(d, -2 * (d / 3) + 1), 0.0);
    }
  }
  // Directions spelled out: "down" moves row 0 to row 1 and the last row to row 0; "right" column 0 to 1.
  cv::Mat m(3, 4, CV_32FC1);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m.at<float>(r, c) = float(10 * r + c);
  const cv::Mat down = ops::shiftDown(m), right = ops::shiftRight(m);
  CHECK(down.at<float>(1, 2) == 2.0f);
  CHECK(down.at<float>(0, 2) == 22.0f);
  CHECK(right.at<float>(1, 1) == 10.0f);
  CHECK(right.at<float>(1, 0) == 13.0f);
}

// =========================================================================================================
// Gabor
// =========================================================================================================

TEST_CASE("gabor: the impulse response is the Gabor function of the spec", "[functions][reference]") {
  const cv::Mat imp = impulse(31, 31, 15, 15, 1.0f);
  for (auto [o, f] :
       {std::pair{0, 0}, {2, 3}, {-3, 7}, {4, 16}, {8, 1}, {-8, 5}, {100, -5}, {INT_MIN, INT_MAX}, {1, 10}}) {
    INFO("O " << o << " F " << f);
    const std::vector<double> k = gabor_kernel_ref(o, f, 11, 11);
    check_image(ops::gabor(imp, o, f),
                make_ref(31, 31,
                         [&](int r, int c) {
                           const int x = c - 15, y = r - 15;
                           return (std::abs(x) <= 5 && std::abs(y) <= 5) ? k[(y + 5) * 11 + (x + 5)] : 0.0;
                         }),
                1e-6);
  }
  // Orientation 4 (theta = pi/2) puts the carrier along y: on the vertical axis through the centre
  // x' = y and y' = 0, so the response is exp(-y^2 / (2 sigma^2)) cos(2 pi y / lambda).
  const cv::Mat v = ops::gabor(imp, 4, 2);  // lambda 4, sigma 2.24
  for (int y = -5; y <= 5; ++y) {
    const double sigma = 0.56 * 4;
    CHECK(v.at<float>(15 + y, 15) ==
          Approx(std::exp(-y * y / (2 * sigma * sigma)) * std::cos(2 * kPi * y / 4)).margin(1e-6));
  }
  // Random image against a direct correlation.
  std::mt19937 rng(18);
  const cv::Mat a = random_image(rng, 21, 24, 0, 255);
  const auto k = gabor_kernel_ref(3, 6, 11, 11);
  check_image(ops::gabor(a, 3, 6), correlate(to_ref(a), k, 11, 11), 1e-5 * sum_abs(k) * 255);
}

TEST_CASE("gabor2: kernel odd_size(P1) wide and odd_size(P2) high", "[functions][reference]") {
  const cv::Mat imp = impulse(31, 31, 15, 15, 1.0f);
  for (auto [p1, p2] : {std::pair{-4, 9}, {0, 0}, {12, 10}, {16, 16}, {16, 3}, {2, -16}}) {
    const int w = size_ref(p1), h = size_ref(p2);
    INFO("P1 " << p1 << " P2 " << p2 << " -> " << w << "x" << h);
    const std::vector<double> k = gabor_kernel_ref(-2, 4, w, h);
    check_image(ops::gabor2(imp, -2, 4, p1, p2),
                make_ref(31, 31,
                         [&](int r, int c) {
                           const int x = c - 15, y = r - 15;
                           return (std::abs(x) <= w / 2 && std::abs(y) <= h / 2) ? k[(y + h / 2) * w + (x + w / 2)]
                                                                                 : 0.0;
                         }),
                1e-6);
  }
  // Random images, including large kernels and images smaller than the kernel.
  std::mt19937 rng(19);
  for (cv::Size s : {cv::Size(26, 22), cv::Size(5, 4), cv::Size(1, 1), cv::Size(40, 3)}) {
    const cv::Mat a = random_image(rng, s.height, s.width, 0, 255);
    for (auto [p1, p2] : {std::pair{16, 16}, {14, 8}, {10, 12}, {5, 5}}) {
      const int w = size_ref(p1), h = size_ref(p2);
      INFO("size " << s.width << "x" << s.height << " kernel " << w << "x" << h);
      const auto k = gabor_kernel_ref(5, 9, w, h);
      check_image(ops::gabor2(a, 5, 9, p1, p2), correlate(to_ref(a), k, w, h), 1e-5 * sum_abs(k) * 255);
    }
  }
}

TEST_CASE("gaborDown: area down-sample by scale_factor(P0), Gabor 11x11, linear back up", "[functions][reference]") {
  std::mt19937 rng(20);
  const cv::Mat a = random_image(rng, 16, 24, 0, 255);
  const Ref A = to_ref(a);
  for (double p0 : {40.0, 100.0, -70.0, 250.0, 150.0}) {
    const int f = factor_ref(p0);
    const int dw = ceil_div(a.cols, f), dh = ceil_div(a.rows, f);
    INFO("P0 " << p0 << " -> factor " << f << ", " << dw << "x" << dh);
    const auto k = gabor_kernel_ref(2, 5, 11, 11);
    const Ref small = area_down(A, dw, dh);
    const Ref filtered = correlate(small, k, 11, 11);
    const Ref up = linear_up(filtered, a.cols, a.rows);
    check_image(ops::gaborDown(a, 2, 5, p0), make_ref(a.rows, a.cols, [&](int r, int c) { return clampd(up(r, c)); }),
                1e-5 * sum_abs(k) * 255);
  }
  // Factor 1 is plain gabor.
  const cv::Mat g1 = ops::gaborDown(a, 2, 5, 31.0), g = ops::gabor(a, 2, 5);
  CHECK(cv::norm(g1, g, cv::NORM_INF) == 0.0);
}

// =========================================================================================================
// Whole-image statistics, scale, morphology
// =========================================================================================================

TEST_CASE("minValue, maxValue, avgValue", "[functions][reference]") {
  std::mt19937 rng(21);
  for (cv::Size s : {cv::Size(13, 11), cv::Size(1, 1), cv::Size(320, 240), cv::Size(3, 2)}) {
    const cv::Mat a = random_image(rng, s.height, s.width, -kLimit, kLimit);
    const Ref A = to_ref(a);
    double mn = kInf, mx = -kInf, sum = 0;
    for (double v : A.v) {
      mn = std::min(mn, v);
      mx = std::max(mx, v);
      sum += v;
    }
    const double mean = sum / A.v.size();
    INFO("size " << s.width << "x" << s.height);
    check_image(ops::minValue(a), make_ref(a.rows, a.cols, [&](int, int) { return mn; }), 0.0);
    check_image(ops::maxValue(a), make_ref(a.rows, a.cols, [&](int, int) { return mx; }), 0.0);
    check_image(ops::avgValue(a), make_ref(a.rows, a.cols, [&](int, int) { return mean; }), 1e-2, 1e-6);
  }
}

TEST_CASE("reScale: area down-sample by scale_factor(P0) and linear back up", "[functions][reference]") {
  std::mt19937 rng(22);
  for (cv::Size s : {cv::Size(16, 12), cv::Size(10, 7), cv::Size(5, 3), cv::Size(33, 1), cv::Size(1, 1)}) {
    const cv::Mat a = random_image(rng, s.height, s.width, 0, 255);
    const Ref A = to_ref(a);
    for (double p0 : {40.0, -64.0, 100.0, 255.0, 1e6}) {
      const int f = factor_ref(p0);
      INFO("size " << s.width << "x" << s.height << " P0 " << p0 << " factor " << f);
      const Ref want = linear_up(area_down(A, ceil_div(s.width, f), ceil_div(s.height, f)), s.width, s.height);
      check_image(ops::reScale(a, p0), want, 1e-3);
    }
    // Factor 1 returns the input.
    check_image(ops::reScale(a, 10.0), A, 0.0);
  }
}

TEST_CASE("localMin, localMax: rectangle of odd_size(P1) x odd_size(P2), outside pixels ignored",
          "[functions][reference]") {
  std::mt19937 rng(23);
  for (cv::Size s : {cv::Size(19, 15), cv::Size(3, 2), cv::Size(1, 1)}) {
    const cv::Mat a = random_image(rng, s.height, s.width, -500, 500);
    const Ref A = to_ref(a);
    for (auto [p1, p2] : {std::pair{0, 0}, {4, -9}, {16, 1}, {1000, -1000}, {-6, 14}}) {
      const int w = size_ref(p1), h = size_ref(p2);
      INFO("size " << s.width << "x" << s.height << " P1 " << p1 << " P2 " << p2 << " -> " << w << "x" << h);
      check_image(ops::localMin(a, p1, p2), morph_ref(A, rect_mask(w, h), true), 0.0);
      check_image(ops::localMax(a, p1, p2), morph_ref(A, rect_mask(w, h), false), 0.0);
    }
  }
}

TEST_CASE("localAvg: box mean of odd_size(P1) x odd_size(P2)", "[functions][reference]") {
  std::mt19937 rng(24);
  const cv::Mat a = random_image(rng, 21, 25, 0, 255);
  const Ref A = to_ref(a);
  for (auto [p1, p2] : {std::pair{0, 0}, {4, -9}, {6, 6}, {16, 1}, {-11, 14}, {1000, -1000}}) {
    const int w = size_ref(p1), h = size_ref(p2);
    INFO("P1 " << p1 << " P2 " << p2 << " -> " << w << "x" << h);
    check_image(ops::localAvg(a, p1, p2), correlate(A, box_kernel(w, h), w, h), 1e-3);
  }
}

TEST_CASE("erode, dilate: ellipse of odd_size(P1) x odd_size(P2), outside pixels ignored", "[functions][reference]") {
  // The 3x3 ellipse is a cross, the 5x5 one a disc without its corners.
  const auto e3 = ellipse_mask(3, 3);
  CHECK(e3 == std::vector<std::vector<bool>>{{false, true, false}, {true, true, true}, {false, true, false}});
  const auto e5 = ellipse_mask(5, 5);
  CHECK(e5 == std::vector<std::vector<bool>>{{false, false, true, false, false},
                                             {true, true, true, true, true},
                                             {true, true, true, true, true},
                                             {true, true, true, true, true},
                                             {false, false, true, false, false}});
  std::mt19937 rng(25);
  for (cv::Size s : {cv::Size(23, 19), cv::Size(2, 3), cv::Size(1, 1)}) {
    const cv::Mat a = random_image(rng, s.height, s.width, -500, 500);
    const Ref A = to_ref(a);
    for (auto [p1, p2] : {std::pair{0, 0}, {4, 4}, {4, -9}, {16, 1}, {-16, 16}, {10, 6}, {INT_MIN, 2}}) {
      const int w = size_ref(p1), h = size_ref(p2);
      INFO("size " << s.width << "x" << s.height << " P1 " << p1 << " P2 " << p2 << " -> " << w << "x" << h);
      check_image(ops::erode(a, p1, p2), morph_ref(A, ellipse_mask(w, h), true), 0.0);
      check_image(ops::dilate(a, p1, p2), morph_ref(A, ellipse_mask(w, h), false), 0.0);
    }
  }
}

TEST_CASE("canny: a vertical step gives one edge column; weak steps and flat images none", "[functions][reference]") {
  auto step = [](float left, float right) {
    cv::Mat m(16, 20, CV_32FC1);
    for (int r = 0; r < 16; ++r)
      for (int c = 0; c < 20; ++c) m.at<float>(r, c) = c < 10 ? left : right;
    return m;
  };
  // Sobel |dx| is 4·200 = 800 in columns 9 and 10; non-maximum suppression keeps a pixel that is greater
  // than its left neighbour and not smaller than its right one, so column 9 is the edge. 800 > 150: strong.
  const Ref edge9 = make_ref(16, 20, [](int, int c) { return c == 9 ? 255.0 : 0.0; });
  check_image(ops::canny(step(0, 200)), edge9, 0.0);
  // Saturation to 8 bits first: -5000 and 5000 become 0 and 255.
  check_image(ops::canny(step(-5000, 5000)), edge9, 0.0);
  check_image(ops::canny(step(0.4f, 200.3f)), edge9, 0.0);
  // A step of 30 gives a gradient of 120: above the low threshold (50) but below the high one (150),
  // with no strong pixel to connect to, so no edge. A step of 40 (160) is strong.
  check_image(ops::canny(step(100, 130)), make_ref(16, 20, [](int, int) { return 0.0; }), 0.0);
  check_image(ops::canny(step(100, 140)), edge9, 0.0);
  check_image(ops::canny(filled(16, 20, 77.0f)), make_ref(16, 20, [](int, int) { return 0.0; }), 0.0);
  // Output values are only 0 and 255.
  std::mt19937 rng(26);
  const cv::Mat out = ops::canny(random_image(rng, 40, 40, 0, 255));
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c) {
      const float v = out.at<float>(r, c);
      CHECK((v == 0.0f || v == 255.0f));
    }
}
