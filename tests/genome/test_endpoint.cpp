// The endpoints that turn a program's output into a mask (endpoint.hpp), their genes, and the thesis' search,
// which must not see them.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "cgpip/functions/ops.hpp"
#include "cgpip/genome/detector.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/mutation.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "support/error_message.hpp"

using namespace cgpip;

namespace {

cv::Mat random_output(cv::Size size, std::uint64_t seed, float lo = -40.f, float hi = 300.f) {
  cv::Mat m(size, CV_32FC1);
  Rng rng(seed);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) m.at<float>(r, c) = static_cast<float>(rng.uniform_real(lo, hi));
  return m;
}

// The adaptive rule by hand: the rounded mean of the clamped (2r+1)² neighbourhood of the 8-bit output.
cv::Mat adaptive_reference(const cv::Mat& out, int r, int offset) {
  const cv::Mat u8 = ops::saturate8(out);
  cv::Mat mask(out.size(), CV_8UC1);
  for (int y = 0; y < u8.rows; ++y)
    for (int x = 0; x < u8.cols; ++x) {
      long sum = 0;
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx)
          sum += u8.at<unsigned char>(std::clamp(y + dy, 0, u8.rows - 1), std::clamp(x + dx, 0, u8.cols - 1));
      const long n = (2L * r + 1) * (2L * r + 1);
      const long mean = (2 * sum + n) / (2 * n);  // rounded; n is odd, so there are no ties
      mask.at<unsigned char>(y, x) = u8.at<unsigned char>(y, x) > mean - offset ? 255 : 0;
    }
  return mask;
}

}  // namespace

TEST_CASE("endpoints: the adaptive mask is the local-mean rule, computed by hand") {
  for (int t = 0; t < 12; ++t) {
    const cv::Size size(7 + 3 * t, 5 + 2 * t);
    const cv::Mat out = random_output(size, 100 + static_cast<std::uint64_t>(t));
    const int r = 1 + (t * 5) % 20;  // also blocks larger than the image
    const int offset = -10 + 3 * t;
    const EndpointGenes g{EndpointKind::adaptive, r, offset};
    const cv::Mat mask = endpoint_mask(out, g, 0.0, false);
    REQUIRE(cv::countNonZero(mask != adaptive_reference(out, r, offset)) == 0);
    // Inverted is the exact complement.
    REQUIRE(cv::countNonZero((endpoint_mask(out, g, 0.0, true) ^ mask) != 255) == 0);
  }
}

TEST_CASE("endpoints: Otsu follows a change of brightness that defeats the global threshold") {
  // Two populations, dark background and a bright object; then the same image 60 grey levels darker.
  cv::Mat out(40, 40, CV_32FC1, cv::Scalar(60));
  out(cv::Rect(10, 10, 15, 15)).setTo(170);
  out += random_output(out.size(), 3, -8.f, 8.f);
  const cv::Mat darker = out - 60;
  const EndpointGenes otsu{EndpointKind::otsu, 8, 0};
  const cv::Mat m1 = endpoint_mask(out, otsu, 0.0, false), m2 = endpoint_mask(darker, otsu, 0.0, false);
  CHECK(cv::countNonZero(m1) == 15 * 15);
  CHECK(cv::countNonZero(m1 != m2) == 0);
  // The global threshold, right on the first image, loses the object on the second.
  const EndpointGenes global{};
  CHECK(cv::countNonZero(endpoint_mask(out, global, 125.0, false)) == 15 * 15);
  CHECK(cv::countNonZero(endpoint_mask(darker, global, 125.0, false)) == 0);
  CHECK(cv::countNonZero((endpoint_mask(out, otsu, 0.0, true) ^ m1) != 255) == 0);
}

TEST_CASE("endpoints: the list of kinds parses, and refuses unknown names") {
  CHECK(EndpointKinds::parse("genome-threshold") == EndpointKinds::thesis());
  CHECK(EndpointKinds::parse("global") == EndpointKinds::thesis());
  CHECK(EndpointKinds::parse("global,otsu,adaptive") == EndpointKinds::all());
  const auto two = EndpointKinds::parse("adaptive,otsu");
  REQUIRE(two);
  CHECK(two->count() == 2);
  CHECK(two->nth(0) == EndpointKind::otsu);
  CHECK(two->nth(1) == EndpointKind::adaptive);
  CHECK(two->to_string() == "otsu,adaptive");
  CHECK_FALSE(EndpointKinds::parse(""));
  CHECK_FALSE(EndpointKinds::parse("otsu,median"));
  CHECK_FALSE(EndpointKinds::parse("otsu,"));
}

TEST_CASE("endpoints: a thesis search draws no endpoint gene, whatever the endpoint rate") {
  Rng a(5), b(5);
  const Genome ga = random_genome(30, 7, a), gb = random_genome(30, 7, b, EndpointKinds::thesis());
  REQUIRE(ga == gb);
  MutationSettings never, always;
  never.endpoint_rate = 0.0;
  always.endpoint_rate = 1.0;
  Genome pa = ga, pb = gb;
  for (int t = 0; t < 200; ++t) {
    pa = mutate(pa, a, never);
    pb = mutate(pb, b, always);
    REQUIRE(pa == pb);
    REQUIRE(pb.endpoint == EndpointGenes{});
  }
}

TEST_CASE("endpoints: a search over every kind tries each kind and keeps the genes in range") {
  Rng rng(9);
  MutationSettings s;
  s.endpoints = EndpointKinds::all();
  Genome g = random_genome(30, 7, rng, s.endpoints);
  int seen[kEndpointKindCount] = {};
  int radius_changes = 0, offset_changes = 0;
  for (int t = 0; t < 3000; ++t) {
    const Genome child = mutate(g, rng, s);
    REQUIRE(validate(child).empty());
    radius_changes += child.endpoint.block_radius != g.endpoint.block_radius;
    offset_changes += child.endpoint.offset != g.endpoint.offset;
    g = child;
    ++seen[static_cast<int>(g.endpoint.kind)];
  }
  for (int k = 0; k < kEndpointKindCount; ++k) CHECK(seen[k] > 300);
  // About 5% of 3000 offspring change one of the three genes: ~50 each, fewer when a redraw lands on the same value.
  CHECK(radius_changes > 20);
  CHECK(offset_changes > 20);
  CHECK(radius_changes < 120);
}

TEST_CASE("endpoints: the phenotype's identity holds exactly the genes its endpoint reads") {
  Rng rng(13);
  Genome g = random_genome(20, 7, rng);
  const StructureKey global = decode(g).key;
  Genome moved = g;
  moved.endpoint.block_radius = 30;
  moved.endpoint.offset = 7;
  CHECK(decode(moved).key == global);  // the global threshold reads neither
  Genome otsu = g;
  otsu.endpoint.kind = EndpointKind::otsu;
  Genome otsu2 = otsu;
  otsu2.threshold = 12.0;
  otsu2.endpoint.offset = -3;
  CHECK(decode(otsu).key != global);
  CHECK(decode(otsu2).key == decode(otsu).key);  // Otsu reads no gene
  Genome adaptive = g;
  adaptive.endpoint.kind = EndpointKind::adaptive;
  Genome adaptive2 = adaptive;
  adaptive2.threshold = 3.0;
  CHECK(decode(adaptive2).key == decode(adaptive).key);
  adaptive2.endpoint.offset += 1;
  CHECK(decode(adaptive2).key != decode(adaptive).key);
}

TEST_CASE("endpoints: the genes round-trip through the genome file, which holds them only when set") {
  Rng rng(17);
  Genome g = random_genome(10, 7, rng);
  CHECK_FALSE(genome_to_json(g).contains("endpoint"));
  CHECK_FALSE(detector_to_json(Detector{g}).contains("endpoint"));
  g.endpoint = {EndpointKind::adaptive, 21, -5};
  const nlohmann::json j = detector_to_json(Detector{g, FitnessType::mcc, true});
  CHECK(j["endpoint"]["kind"] == "adaptive");
  CHECK(j["detector"]["endpoint"] == "adaptive");
  const DetectorFile back = detector_from_json(j);
  CHECK(back.detector == Detector{g, FitnessType::mcc, true});
  CHECK(genome_from_json(genome_to_json(g)) == g);

  auto refused = [&](auto edit) {
    nlohmann::json bad = j;
    edit(bad);
    return test::error_message<GenomeFormatError>([&] { detector_from_json(bad); });
  };
  using Catch::Contains;
  CHECK_THAT(refused([](nlohmann::json& b) { b["detector"]["endpoint"] = "otsu"; }),
             Contains("detector.endpoint") && Contains("\"adaptive\""));
  CHECK_THAT(refused([](nlohmann::json& b) { b["endpoint"]["block_radius"] = 0; }), Contains("block_radius"));
  CHECK_THAT(refused([](nlohmann::json& b) { b["endpoint"]["offset"] = 65; }), Contains("offset"));
  CHECK_THAT(refused([](nlohmann::json& b) { b["endpoint"]["kind"] = "median"; }), Contains("endpoint.kind"));
  CHECK_THAT(refused([](nlohmann::json& b) { b["endpoint"]["extra"] = 1; }), Contains("endpoint.extra"));
  CHECK_THAT(refused([](nlohmann::json& b) { b["endpoint"] = 3; }), Contains("endpoint"));
  CHECK_THAT(refused([](nlohmann::json& b) {
               b["detector"]["fitness_type"] = "mae";
               b["detector"]["inverted"] = false;
             }),
             Contains("mae"));
}

TEST_CASE("endpoints: the detector's result is the endpoint's mask, inverted as the detector says") {
  Rng rng(21);
  Genome g = random_genome(10, 7, rng);
  g.endpoint = {EndpointKind::adaptive, 4, 2};
  const cv::Mat out = random_output({33, 21}, 8);
  CHECK(cv::countNonZero(detector_result(Detector{g, FitnessType::mcc, true}, out) !=
                         ops::adaptive_mask(out, 4, 2, true)) == 0);
  g.endpoint.kind = EndpointKind::otsu;
  CHECK(cv::countNonZero(detector_result(Detector{g}, out) != ops::otsu_mask(out, false)) == 0);
}
