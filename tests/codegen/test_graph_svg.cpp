// graph.svg: the filter as a Graphviz graph with a thumbnail per node, one self-contained file.

#include <catch2/catch.hpp>

#include "cgpip/codegen/graph_svg.hpp"
#include "genome/genome_builder.hpp"
#include "test_frames.hpp"

using namespace cgpip;
using namespace cgpip::codegen;
using namespace cgpip::test;

TEST_CASE("graph.svg shows the planes read, every operation with its genes and thumbnail, and the mask") {
  // avg(gauss2(red), hue), thresholded.
  const Genome g = genome({node("SKIP", 1, 1, {.p0 = 1}), node("gauss2", 1, 1, {.p1 = 5, .p2 = 3}),
                           node("SKIP", 1, 1, {.p0 = 3}), node("avg", 2, 1)},
                          90.0);
  const Phenotype p = decode(g);
  REQUIRE(p.ops.size() == 2);
  const std::vector<Sample> samples = demo_training(1, {96, 72});
  GraphOptions options;
  options.inverted = true;
  const GraphSvg svg = draw_graph(p, samples[0].planes, options);
  INFO(svg.problem);
  REQUIRE(!svg.svg.empty());
  for (const char* text :
       {"red", "hue", "node1", "gauss2", "P1=5 P2=3", "node3", "avg", "mask", "output &lt;= 90 (inverted)"})
    CHECK_THAT(svg.svg, Catch::Contains(text));
  CHECK_THAT(svg.svg, !Catch::Contains("grey"));  // planes the program does not read are not drawn
  // Two planes, two operations and the mask, each with its picture, all inlined.
  std::size_t images = 0;
  for (std::size_t at = svg.svg.find("xlink:href=\"data:image/png;base64,"); at != std::string::npos;
       at = svg.svg.find("xlink:href=\"data:image/png;base64,", at + 1))
    ++images;
  CHECK(images == 5);
  CHECK(svg.svg.find("xlink:href=\"/") == std::string::npos);
  // The edges of the two-input operation say which input is which.
  CHECK_THAT(svg.dot, Catch::Contains("n1 -> n3 [label=\"0\"]"));
  CHECK_THAT(svg.dot, Catch::Contains("p4 -> n3 [label=\"1\"]"));
  CHECK_THAT(svg.dot, Catch::Contains("n3 -> out"));
}

TEST_CASE("without Graphviz there is no SVG and a message that says how to get it") {
  const Genome g = genome({node("gauss", 1, 1)});
  GraphOptions options;
  options.dot_program = "cgpip-test-no-such-dot-program";
  const GraphSvg svg = draw_graph(decode(g), {}, options);
  CHECK(svg.svg.empty());
  CHECK_THAT(svg.problem, Catch::Contains("could not be run"));
  CHECK_THAT(svg.problem, Catch::Contains("apt-get install graphviz"));
  CHECK_THAT(svg.dot, Catch::Contains("gauss"));
}
