// graph.svg: the filter as a Graphviz graph with a thumbnail per node, one self-contained file.

#include <catch2/catch.hpp>

#include "cgpip/codegen/graph_svg.hpp"
#include "cgpip/codegen/report_html.hpp"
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

TEST_CASE("the mask's subtitle in graph.svg and the report name the endpoint") {
  Genome g = genome({node("gauss", 1, 1)}, 90.0);
  struct Case {
    EndpointGenes endpoint;
    bool inverted;
    std::string subtitle;
  };
  for (const Case& c : {Case{{}, false, "output &gt; 90"}, Case{{EndpointKind::otsu, 8, 0}, false, "Otsu per image"},
                        Case{{EndpointKind::otsu, 8, 0}, true, "Otsu per image (inverted)"},
                        Case{{EndpointKind::adaptive, 12, -3}, false, "adaptive 25x25, offset -3"},
                        Case{{EndpointKind::adaptive, 1, 4}, true, "adaptive 3x3, offset 4 (inverted)"}}) {
    g.endpoint = c.endpoint;
    INFO(to_string(c.endpoint.kind) << " -> " << c.subtitle);
    GraphOptions options;
    options.inverted = c.inverted;
    options.dot_program = "cgpip-test-no-such-dot-program";  // the label is in the dot source either way
    const GraphSvg svg = draw_graph(decode(g), {}, options);
    CHECK_THAT(svg.dot, Catch::Contains("<TD>" + c.subtitle + "</TD>"));
    if (c.endpoint.kind != EndpointKind::global_threshold) CHECK_THAT(svg.dot, !Catch::Contains("output &gt;"));

    ReportData d;
    d.class_name = "BlueCupFilter";
    d.threshold = 90;
    d.endpoint = c.endpoint;
    d.inverted = c.inverted;
    const std::string html = report_html(d);
    CHECK_THAT(html, Catch::Contains("Endpoint (" + c.subtitle + ")"));
  }
  ReportData adaptive;
  adaptive.endpoint = {EndpointKind::adaptive, 12, -3};
  CHECK_THAT(report_html(adaptive), Catch::Contains("the mean of the 25&times;25 pixels around it minus -3"));
  ReportData otsu;
  otsu.endpoint = {EndpointKind::otsu, 8, 0};
  CHECK_THAT(report_html(otsu), Catch::Contains("Otsu's threshold, chosen anew on each image"));
  CHECK_THAT(report_html(otsu), !Catch::Contains("above 0"));
}

TEST_CASE("the mask thumbnail in graph.svg is the endpoint's mask") {
  // A blur of the grey plane: under a global threshold at the top of the range the mask is empty, under Otsu it is not,
  // so the two pictures differ.
  const Genome g = genome({node("gauss", 1, 1)}, 255.0);
  Genome otsu = g;
  otsu.endpoint.kind = EndpointKind::otsu;
  const std::vector<Sample> samples = demo_training(1, {96, 72});
  const GraphSvg global_svg = draw_graph(decode(g), samples[0].planes, GraphOptions{});
  const GraphSvg otsu_svg = draw_graph(decode(otsu), samples[0].planes, GraphOptions{});
  INFO(global_svg.problem);
  REQUIRE(!global_svg.svg.empty());
  REQUIRE(!otsu_svg.svg.empty());
  // The same picture everywhere except the mask: only the last image differs.
  const auto last_image = [](const std::string& svg) {
    const std::size_t at = svg.rfind("data:image/png;base64,");
    REQUIRE(at != std::string::npos);
    return svg.substr(at, svg.find('"', at) - at);
  };
  CHECK(last_image(global_svg.svg) != last_image(otsu_svg.svg));
}
