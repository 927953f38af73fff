// The CGP-IP function table (appendix A). The order of the entries is the function gene's value: do not
// reorder, only append. Every impl adapter calls exactly the cgpip::ops function named in its `call`
// template, with the arguments in the same order, so generated code reproduces the interpreter exactly.

#include "cgpip/functions/function_set.hpp"

#include <algorithm>
#include <cstdlib>
#include <iterator>
#include <stdexcept>
#include <string>

#include "cgpip/functions/ops.hpp"

namespace cgpip {
namespace {

// An adapter from (in0, in1, NodeParams) to one ops call: `a` is in0, `b` in1, `p` the genes.
#define CGPIP_IMPL(expr)                                                    \
  +[]([[maybe_unused]] const cv::Mat& a, [[maybe_unused]] const cv::Mat& b, \
      [[maybe_unused]] const NodeParams& p) -> cv::Mat { return (expr); }

// Canonical genes (FunctionInfo::canonical): one representative of each class of genes that the
// sanitising rules of ops.hpp map to the same computation.
NodeParams canonical_sizes(const NodeParams& p) {
  NodeParams c = p;
  c.p1 = ops::odd_size(p.p1);
  c.p2 = ops::odd_size(p.p2);
  return c;
}
NodeParams canonical_median(const NodeParams& p) {
  NodeParams c = p;
  c.p1 = (p.p1 >= 4 || p.p1 <= -4) ? 5 : 3;
  return c;
}
NodeParams canonical_sobel(const NodeParams& p) {
  NodeParams c = p;
  c.p1 = std::abs(p.p1 % 3);
  c.p2 = std::abs(p.p2 % 3);
  if (c.p1 == 0 && c.p2 == 0) c.p1 = 1;
  return c;
}
// P0 only matters through scale_factor; 32·(f − 1) is the smallest |P0| with factor f.
double canonical_scale_p0(double p0) { return 32.0 * (ops::scale_factor(p0) - 1); }
// theta = O·pi/8 and psi = 0 make the kernel even in x', so O and O ± 8 give the same kernel.
int canonical_orientation(int o) { return ((std::clamp(o, -8, 8) % 8) + 8) % 8; }
NodeParams canonical_rescale(const NodeParams& p) {
  NodeParams c = p;
  c.p0 = canonical_scale_p0(p.p0);
  return c;
}
NodeParams canonical_gabor(const NodeParams& p) {
  NodeParams c = p;
  c.orientation = canonical_orientation(p.orientation);
  c.frequency = std::clamp(p.frequency, 0, 16);
  return c;
}
NodeParams canonical_gabor2(const NodeParams& p) { return canonical_sizes(canonical_gabor(p)); }
NodeParams canonical_gabor_down(const NodeParams& p) { return canonical_rescale(canonical_gabor(p)); }

constexpr std::uint8_t kGeneP1P2 = kGeneP1 | kGeneP2;
constexpr std::uint8_t kGeneOF = kGeneOrientation | kGeneFrequency;

// The table keeps one function to a line or two, in appendix A's order, so a reader can scan it.
// clang-format off
constexpr FunctionInfo kTable[] = {
    // ---- flow and inputs: resolved away by decoding, no image work ----
    {.name = "NOP", .arity = 1, .is_nop = true, .call = "{0}",
     .doc = "No operation: returns its first input."},
    {.name = "INP", .arity = 0, .input_move = InputMove::next, .call = "",
     .doc = "Returns the current input plane, then moves the input pointer forward (wrapping)."},
    {.name = "INPP", .arity = 0, .input_move = InputMove::previous, .call = "",
     .doc = "Moves the input pointer backward (wrapping), then returns the input plane."},
    {.name = "SKIP", .arity = 0, .genes = kGeneP0, .input_move = InputMove::skip, .call = "",
     .doc = "Moves the input pointer by (int)P0 (wrapping), then returns the input plane."},

    // ---- arithmetic ----
    {.name = "add", .arity = 2, .impl = CGPIP_IMPL(ops::add(a, b)), .call = "cgpip::ops::add({0}, {1})",
     .doc = "a + b, clamped to +-kLimit."},
    {.name = "sub", .arity = 2, .impl = CGPIP_IMPL(ops::sub(a, b)), .call = "cgpip::ops::sub({0}, {1})",
     .doc = "a - b, clamped to +-kLimit."},
    {.name = "mul", .arity = 2, .impl = CGPIP_IMPL(ops::mul(a, b)), .call = "cgpip::ops::mul({0}, {1})",
     .doc = "a * b, clamped to +-kLimit."},
    {.name = "absDiff", .arity = 2, .impl = CGPIP_IMPL(ops::absDiff(a, b)),
     .call = "cgpip::ops::absDiff({0}, {1})", .doc = "|a - b|, clamped to kLimit."},
    {.name = "avg", .arity = 2, .impl = CGPIP_IMPL(ops::avg(a, b)), .call = "cgpip::ops::avg({0}, {1})",
     .doc = "(a + b) / 2, computed as 0.5a + 0.5b (cannot overflow)."},
    {.name = "max", .arity = 2, .impl = CGPIP_IMPL(ops::max(a, b)), .call = "cgpip::ops::max({0}, {1})",
     .doc = "Per-pixel maximum of a and b."},
    {.name = "min", .arity = 2, .impl = CGPIP_IMPL(ops::min(a, b)), .call = "cgpip::ops::min({0}, {1})",
     .doc = "Per-pixel minimum of a and b."},
    {.name = "const", .arity = 0, .genes = kGeneP0, .impl = CGPIP_IMPL(ops::constant(a, p.p0)),
     .call = "cgpip::ops::constant({0}, {p0})",
     .doc = "Every pixel = P0 (NaN -> 0, clamped to +-kLimit); the input only gives the size."},
    {.name = "addc", .arity = 1, .genes = kGeneP0, .impl = CGPIP_IMPL(ops::addc(a, p.p0)),
     .call = "cgpip::ops::addc({0}, {p0})", .doc = "a + P0 (P0: NaN -> 0, clamped to +-kLimit), clamped to +-kLimit."},
    {.name = "subc", .arity = 1, .genes = kGeneP0, .impl = CGPIP_IMPL(ops::subc(a, p.p0)),
     .call = "cgpip::ops::subc({0}, {p0})", .doc = "a - P0 (P0: NaN -> 0, clamped to +-kLimit), clamped to +-kLimit."},
    {.name = "mulc", .arity = 1, .genes = kGeneP0, .impl = CGPIP_IMPL(ops::mulc(a, p.p0)),
     .call = "cgpip::ops::mulc({0}, {p0})", .doc = "a * P0 (P0: NaN -> 0, clamped to +-kLimit), clamped to +-kLimit."},
    {.name = "log", .arity = 1, .impl = CGPIP_IMPL(ops::log(a)), .call = "cgpip::ops::log({0})",
     .doc = "ln(1 + |a|)."},
    {.name = "exp", .arity = 1, .impl = CGPIP_IMPL(ops::exp(a)), .call = "cgpip::ops::exp({0})",
     .doc = "exp(min(a, ln kLimit)), so at most kLimit."},
    {.name = "sqrt", .arity = 1, .impl = CGPIP_IMPL(ops::sqrt(a)), .call = "cgpip::ops::sqrt({0})",
     .doc = "sqrt(|a|)."},

    // ---- thresholds and normalising ----
    {.name = "threshold", .arity = 1, .genes = kGeneP0, .impl = CGPIP_IMPL(ops::threshold(a, p.p0)),
     .call = "cgpip::ops::threshold({0}, {p0})", .doc = "255 where a > P0 (exact double compare, NaN -> 0), else 0."},
    {.name = "thresholdbw", .arity = 1, .impl = CGPIP_IMPL(ops::thresholdbw(a)),
     .call = "cgpip::ops::thresholdbw({0})", .doc = "255 where a > 64, else 0."},
    {.name = "normalize", .arity = 1, .impl = CGPIP_IMPL(ops::normalize(a)),
     .call = "cgpip::ops::normalize({0})", .doc = "Min-max normalisation to 0..255; a constant image gives 0."},
    {.name = "minc", .arity = 1, .genes = kGeneP0, .impl = CGPIP_IMPL(ops::minc(a, p.p0)),
     .call = "cgpip::ops::minc({0}, {p0})", .doc = "min(a, P0) (P0: NaN -> 0, clamped to +-kLimit)."},
    {.name = "maxc", .arity = 1, .genes = kGeneP0, .impl = CGPIP_IMPL(ops::maxc(a, p.p0)),
     .call = "cgpip::ops::maxc({0}, {p0})", .doc = "max(a, P0) (P0: NaN -> 0, clamped to +-kLimit)."},
    {.name = "localNormalize", .arity = 1, .genes = kGeneP1P2, .impl = CGPIP_IMPL(ops::localNormalize(a, p.p1, p.p2)),
     .call = "cgpip::ops::localNormalize({0}, {p1}, {p2})",
     .doc = "128 + 64(a - mean)/(stddev + 1) over an odd_size(P1) x odd_size(P2) box, clamped to +-kLimit.", .canonical = canonical_sizes},

    // ---- filters ----
    {.name = "laplace", .arity = 1, .impl = CGPIP_IMPL(ops::laplace(a)), .call = "cgpip::ops::laplace({0})",
     .doc = "Laplacian, ksize 3 ([2 0 2; 0 -8 0; 2 0 2]), clamped to +-kLimit."},
    {.name = "gauss", .arity = 1, .impl = CGPIP_IMPL(ops::gauss(a)), .call = "cgpip::ops::gauss({0})",
     .doc = "Gaussian blur 5x5, sigma 1.1 (from the size)."},
    {.name = "gauss2", .arity = 1, .genes = kGeneP1P2, .impl = CGPIP_IMPL(ops::gauss2(a, p.p1, p.p2)),
     .call = "cgpip::ops::gauss2({0}, {p1}, {p2})",
     .doc = "Gaussian blur odd_size(P1) x odd_size(P2) (3..17), sigma from each size.", .canonical = canonical_sizes},
    {.name = "sobelx", .arity = 1, .impl = CGPIP_IMPL(ops::sobelx(a)), .call = "cgpip::ops::sobelx({0})",
     .doc = "Sobel d/dx, ksize 3, clamped to +-kLimit."},
    {.name = "sobely", .arity = 1, .impl = CGPIP_IMPL(ops::sobely(a)), .call = "cgpip::ops::sobely({0})",
     .doc = "Sobel d/dy, ksize 3, clamped to +-kLimit."},
    {.name = "sobel", .arity = 1, .genes = kGeneP1P2, .impl = CGPIP_IMPL(ops::sobel(a, p.p1, p.p2)),
     .call = "cgpip::ops::sobel({0}, {p1}, {p2})",
     .doc = "Sobel ksize 3, orders |P1| mod 3 and |P2| mod 3 (both 0 -> dx 1), clamped to +-kLimit.", .canonical = canonical_sobel},
    {.name = "smoothMedian", .arity = 1, .genes = kGeneP1, .impl = CGPIP_IMPL(ops::smoothMedian(a, p.p1)),
     .call = "cgpip::ops::smoothMedian({0}, {p1})", .doc = "Median filter, 5x5 if |P1| >= 4 else 3x3.", .canonical = canonical_median},
    {.name = "smoothBilateral", .arity = 1, .impl = CGPIP_IMPL(ops::smoothBilateral(a)),
     .call = "cgpip::ops::smoothBilateral({0})", .doc = "Bilateral filter, d 5, sigmaColor 25, sigmaSpace 5."},
    {.name = "smoothBlur", .arity = 1, .impl = CGPIP_IMPL(ops::smoothBlur(a)),
     .call = "cgpip::ops::smoothBlur({0})", .doc = "Box blur 5x5."},
    {.name = "unsharpen", .arity = 1, .impl = CGPIP_IMPL(ops::unsharpen(a)),
     .call = "cgpip::ops::unsharpen({0})", .doc = "2a - gauss(a), clamped to +-kLimit."},

    // ---- circular shifts ----
    {.name = "shiftDown", .arity = 1, .impl = CGPIP_IMPL(ops::shiftDown(a)),
     .call = "cgpip::ops::shiftDown({0})", .doc = "Circular shift one row down."},
    {.name = "shiftUp", .arity = 1, .impl = CGPIP_IMPL(ops::shiftUp(a)), .call = "cgpip::ops::shiftUp({0})",
     .doc = "Circular shift one row up."},
    {.name = "shiftLeft", .arity = 1, .impl = CGPIP_IMPL(ops::shiftLeft(a)),
     .call = "cgpip::ops::shiftLeft({0})", .doc = "Circular shift one column left."},
    {.name = "shiftRight", .arity = 1, .impl = CGPIP_IMPL(ops::shiftRight(a)),
     .call = "cgpip::ops::shiftRight({0})", .doc = "Circular shift one column right."},
    {.name = "shiftX", .arity = 1, .genes = kGeneP1, .impl = CGPIP_IMPL(ops::shiftX(a, p.p1)),
     .call = "cgpip::ops::shiftX({0}, {p1})", .doc = "Circular shift by P1 columns (positive = right, modulo width)."},
    {.name = "shiftY", .arity = 1, .genes = kGeneP2, .impl = CGPIP_IMPL(ops::shiftY(a, p.p2)),
     .call = "cgpip::ops::shiftY({0}, {p2})", .doc = "Circular shift by P2 rows (positive = down, modulo height)."},
    {.name = "shiftXY", .arity = 1, .genes = kGeneP1P2, .impl = CGPIP_IMPL(ops::shiftXY(a, p.p1, p.p2)),
     .call = "cgpip::ops::shiftXY({0}, {p1}, {p2})", .doc = "Circular shift by P1 columns and P2 rows."},

    // ---- Gabor ----
    {.name = "gabor", .arity = 1, .genes = kGeneOF,
     .impl = CGPIP_IMPL(ops::gabor(a, p.orientation, p.frequency)), .call = "cgpip::ops::gabor({0}, {o}, {f})",
     .doc = "Gabor 11x11: theta O*pi/8 (O in -8..8), lambda 2+F (F in 0..16), sigma 0.56 lambda, gamma 0.5; clamped.", .canonical = canonical_gabor},
    {.name = "gabor2", .arity = 1, .genes = kGeneOF | kGeneP1P2,
     .impl = CGPIP_IMPL(ops::gabor2(a, p.orientation, p.frequency, p.p1, p.p2)),
     .call = "cgpip::ops::gabor2({0}, {o}, {f}, {p1}, {p2})",
     .doc = "Gabor as gabor with an odd_size(P1) x odd_size(P2) kernel; clamped.", .canonical = canonical_gabor2},
    {.name = "gaborDown", .arity = 1, .genes = kGeneOF | kGeneP0,
     .impl = CGPIP_IMPL(ops::gaborDown(a, p.orientation, p.frequency, p.p0)),
     .call = "cgpip::ops::gaborDown({0}, {o}, {f}, {p0})",
     .doc = "Down-sample by scale_factor(P0) (1..8), Gabor 11x11, back to full size; clamped.", .canonical = canonical_gabor_down},

    // ---- whole-image statistics ----
    {.name = "minValue", .arity = 1, .impl = CGPIP_IMPL(ops::minValue(a)), .call = "cgpip::ops::minValue({0})",
     .doc = "Every pixel = the minimum of a."},
    {.name = "maxValue", .arity = 1, .impl = CGPIP_IMPL(ops::maxValue(a)), .call = "cgpip::ops::maxValue({0})",
     .doc = "Every pixel = the maximum of a."},
    {.name = "avgValue", .arity = 1, .impl = CGPIP_IMPL(ops::avgValue(a)), .call = "cgpip::ops::avgValue({0})",
     .doc = "Every pixel = the mean of a."},

    // ---- scale, morphology, edges ----
    {.name = "reScale", .arity = 1, .genes = kGeneP0, .impl = CGPIP_IMPL(ops::reScale(a, p.p0)),
     .call = "cgpip::ops::reScale({0}, {p0})",
     .doc = "Down-sample by scale_factor(P0) (1..8, INTER_AREA) and back up (INTER_LINEAR).", .canonical = canonical_rescale},
    {.name = "localMin", .arity = 1, .genes = kGeneP1P2, .impl = CGPIP_IMPL(ops::localMin(a, p.p1, p.p2)),
     .call = "cgpip::ops::localMin({0}, {p1}, {p2})", .doc = "Minimum over an odd_size(P1) x odd_size(P2) rectangle.", .canonical = canonical_sizes},
    {.name = "localMax", .arity = 1, .genes = kGeneP1P2, .impl = CGPIP_IMPL(ops::localMax(a, p.p1, p.p2)),
     .call = "cgpip::ops::localMax({0}, {p1}, {p2})", .doc = "Maximum over an odd_size(P1) x odd_size(P2) rectangle.", .canonical = canonical_sizes},
    {.name = "localAvg", .arity = 1, .genes = kGeneP1P2, .impl = CGPIP_IMPL(ops::localAvg(a, p.p1, p.p2)),
     .call = "cgpip::ops::localAvg({0}, {p1}, {p2})", .doc = "Mean over an odd_size(P1) x odd_size(P2) box.", .canonical = canonical_sizes},
    {.name = "erode", .arity = 1, .genes = kGeneP1P2, .impl = CGPIP_IMPL(ops::erode(a, p.p1, p.p2)),
     .call = "cgpip::ops::erode({0}, {p1}, {p2})", .doc = "Erosion with an odd_size(P1) x odd_size(P2) ellipse.", .canonical = canonical_sizes},
    {.name = "dilate", .arity = 1, .genes = kGeneP1P2, .impl = CGPIP_IMPL(ops::dilate(a, p.p1, p.p2)),
     .call = "cgpip::ops::dilate({0}, {p1}, {p2})", .doc = "Dilation with an odd_size(P1) x odd_size(P2) ellipse.", .canonical = canonical_sizes},
    {.name = "canny", .arity = 1, .impl = CGPIP_IMPL(ops::canny(a)), .call = "cgpip::ops::canny({0})",
     .doc = "Canny edges (50/150, aperture 3) of the 8-bit saturated input: 0 or 255."},
};
// clang-format on

#undef CGPIP_IMPL

static_assert(std::size(kTable) == 54, "the CGP-IP function set has 54 entries");

}  // namespace

std::span<const FunctionInfo> function_set() { return kTable; }

const FunctionInfo& function_info(int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= std::size(kTable)) {
    throw std::out_of_range("cgpip::function_info: no function with index " + std::to_string(index));
  }
  return kTable[index];
}

std::optional<int> find_function(std::string_view name) {
  for (std::size_t i = 0; i < std::size(kTable); ++i) {
    if (kTable[i].name == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

}  // namespace cgpip
