#include <catch2/catch.hpp>

#include <opencv2/core.hpp>

#include "cgpip/genome/interpreter.hpp"
#include "genome/genome_builder.hpp"

using namespace cgpip;
using namespace cgpip::test;

namespace {

std::vector<cv::Mat> random_planes(int n, cv::Size size, std::uint64_t seed) {
  cv::RNG rng(seed);
  std::vector<cv::Mat> planes;
  for (int k = 0; k < n; ++k) {
    cv::Mat p(size, CV_32FC1);
    rng.fill(p, cv::RNG::UNIFORM, 0, 255);
    planes.push_back(p);
  }
  return planes;
}

}  // namespace

TEST_CASE("the interpreter computes the program on the resolved input planes") {
  NodeParams half;
  half.p0 = 0.5;
  NodeParams skip2;
  skip2.p0 = 2;
  // 0: INP -> plane 0 (ptr 1); 1: SKIP 2 -> plane 3; 2: sub(node 0, node 1); 3: mulc(node 2) by 0.5;
  // 4: max(node 3, past the start -> plane 3)
  const Genome g =
      genome({node("INP"), node("SKIP", 1, 1, skip2), node("sub", 2, 1), node("mulc", 1, 1, half), node("max", 1, 5)});
  const auto planes = random_planes(7, {9, 6}, 3);
  const cv::Mat out = run_program(decode(g), planes);
  REQUIRE(out.type() == CV_32FC1);
  REQUIRE(out.size() == cv::Size(9, 6));
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 9; ++c) {
      const float p0 = planes[0].at<float>(r, c), p3 = planes[3].at<float>(r, c);
      const float expected = std::max((p0 - p3) * 0.5f, p3);
      REQUIRE(out.at<float>(r, c) == Approx(expected).margin(1e-4));
    }
}

TEST_CASE("every intermediate image is returned in program order") {
  const Genome g = genome({node("INP"), node("sqrt", 1), node("addc", 1, 1, NodeParams{3, 0, 0, 0, 0})});
  const auto planes = random_planes(7, {4, 4}, 5);
  const auto images = run_operations(decode(g), planes);
  REQUIRE(images.size() == 2);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      const float s = std::sqrt(planes[0].at<float>(r, c));
      CHECK(images[0].at<float>(r, c) == Approx(s).margin(1e-4));
      CHECK(images[1].at<float>(r, c) == Approx(s + 3).margin(1e-4));
    }
}

TEST_CASE("the interpreter refuses planes that do not fit the program") {
  const Genome g = genome({node("INP"), node("sqrt", 1)});
  auto planes = random_planes(6, {4, 4}, 1);
  CHECK_THROWS_WITH(run_program(decode(g), planes), Catch::Contains("7 input planes"));
  planes = random_planes(7, {4, 4}, 1);
  planes[3] = cv::Mat(5, 4, CV_32FC1, 0.0f);
  CHECK_THROWS_WITH(run_program(decode(g), planes), Catch::Contains("plane 3"));
}
