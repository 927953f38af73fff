#include <catch2/catch.hpp>

#include <opencv2/core.hpp>

#include "cgpip/functions/function_set.hpp"

using namespace cgpip;

namespace {

NodeParams random_genes(cv::RNG& rng) {
  NodeParams p;
  p.p0 = rng.uniform(-255.0, 255.0);
  p.p1 = rng.uniform(-16, 17);
  p.p2 = rng.uniform(-16, 17);
  p.frequency = rng.uniform(0, 17);
  p.orientation = rng.uniform(-8, 9);
  return p;
}

double max_relative_difference(const cv::Mat& a, const cv::Mat& b) {
  const double scale = std::max(1.0, cv::norm(a, cv::NORM_INF));
  return cv::norm(a, b, cv::NORM_INF) / scale;
}

}  // namespace

TEST_CASE("canonical genes compute the same image and are a fixed point") {
  cv::RNG rng(31);
  cv::Mat a(48, 64, CV_32FC1), b(48, 64, CV_32FC1);
  rng.fill(a, cv::RNG::UNIFORM, 0, 255);
  rng.fill(b, cv::RNG::UNIFORM, 0, 255);
  int with_canonical = 0;
  for (const FunctionInfo& f : function_set()) {
    if (!f.canonical) continue;
    ++with_canonical;
    INFO(f.name);
    int merged = 0;
    for (int t = 0; t < 40; ++t) {
      const NodeParams p = random_genes(rng);
      const NodeParams c = f.canonical(p);
      REQUIRE(f.canonical(c) == c);
      const cv::Mat x = f.impl(a, b, p), y = f.impl(a, b, c);
      const bool gabor = std::string_view(f.name).substr(0, 5) == "gabor";
      if (gabor)
        REQUIRE(max_relative_difference(x, y) < 1e-5);
      else
        REQUIRE(cv::norm(x, y, cv::NORM_INF) == 0.0);
      merged += !(c == p);
    }
    CHECK(merged > 0);  // the rule really merges genes
  }
  CHECK(with_canonical == 13);
}

TEST_CASE("canonical neighbourhood sizes are the odd sizes the functions use") {
  const FunctionInfo& erode = function_info(*find_function("erode"));
  NodeParams p;
  p.p1 = -4;
  p.p2 = 0;
  const NodeParams c = erode.canonical(p);
  CHECK(c.p1 == 5);
  CHECK(c.p2 == 3);
  const FunctionInfo& rescale = function_info(*find_function("reScale"));
  p.p0 = -100.0;  // factor 1 + 100/32 = 4
  CHECK(rescale.canonical(p).p0 == 96.0);
}
