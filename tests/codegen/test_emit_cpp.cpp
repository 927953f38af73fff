// The shape of the generated code: readable statements, exact literals, the runtime header verbatim.

#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "cgpip/codegen/emit_cpp.hpp"
#include "cgpip/codegen/runtime_header.hpp"
#include "genome/genome_builder.hpp"

using namespace cgpip;
using namespace cgpip::codegen;
using namespace cgpip::test;

namespace {

std::string file_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The value of `name = <literal>;` in the code, parsed as a double.
double literal_after(const std::string& code, const std::string& name) {
  const std::size_t at = code.find(name + " = ");
  REQUIRE(at != std::string::npos);
  return std::strtod(code.c_str() + at + name.size() + 3, nullptr);
}

}  // namespace

TEST_CASE("the runtime header written next to generated code is functions/ops.hpp byte for byte") {
  const std::string ops =
      file_text(std::filesystem::path(CGPIP_SOURCE_DIR) / "functions/include/cgpip/functions/ops.hpp");
  REQUIRE(ops.size() > 10000);
  CHECK(std::string(runtime_header_text()) == ops);
  const Genome g = genome({node("gauss", 1, 1)});
  const GeneratedCode code = emit_filter(decode(g), {}, ExportTarget::plain);
  REQUIRE(code.files.size() == 3);
  CHECK(code.files[2].name == kRuntimeHeaderName);
  CHECK(code.files[2].text == ops);
}

TEST_CASE("one statement per operation, named after its genome node, with the function's doc and genes") {
  // node0 INP (grey), node1 INP (red), node2 gauss2(red), node3 sub(gauss2, grey), node4 threshold.
  const Genome g = genome({node("INP"), node("INP"), node("gauss2", 1, 1, {.p1 = -4, .p2 = 6}), node("sub", 1, 3),
                           node("threshold", 1, 1, {.p0 = 12.5})},
                          101.75);
  const Phenotype p = decode(g);
  REQUIRE(p.ops.size() == 3);
  EmitOptions options;
  options.name = "blue cup";
  options.inverted = true;
  const GeneratedCode code = emit_filter(p, options, ExportTarget::plain);
  CHECK(code.class_name == "BlueCupFilter");
  CHECK(code.header().name == "BlueCupFilter.hpp");
  CHECK(code.source().name == "BlueCupFilter.cpp");
  const std::string& src = code.source().text;
  const std::string& hdr = code.header().text;
  INFO(src);
  // Canonical genes: P1 = -4 and P2 = 6 give a 5x7 kernel, printed as the sanitised sizes.
  CHECK_THAT(src, Catch::Contains("const cv::Mat node2 = cgpip::ops::gauss2(red, 5, 7);"));
  CHECK_THAT(src, Catch::Contains("// gauss2, P1 = 5, P2 = 7: Gaussian blur odd_size(P1) x odd_size(P2)"));
  CHECK_THAT(src, Catch::Contains("const cv::Mat node3 = cgpip::ops::sub(node2, grey);"));
  CHECK_THAT(src, Catch::Contains("const cv::Mat node4 = cgpip::ops::threshold(node3, 12.5);"));
  CHECK_THAT(src, Catch::Contains("const cv::Mat& grey = planes[0];"));
  CHECK_THAT(src, Catch::Contains("const cv::Mat& red = planes[1];"));
  CHECK_THAT(src, !Catch::Contains("planes[2]"));
  CHECK_THAT(src, Catch::Contains("return node4;"));
  CHECK_THAT(src, Catch::Contains("cgpip::ops::binarize(output(planes), kThreshold, kInverse)"));
  CHECK_THAT(src, Catch::Contains("#include \"cgpip_ops.hpp\""));
  CHECK(std::regex_search(src, std::regex("const cv::Mat node\\d+ =")));
  std::size_t statements = 0;
  for (std::size_t at = src.find("const cv::Mat node"); at != std::string::npos;
       at = src.find("const cv::Mat node", at + 1))
    ++statements;
  CHECK(statements == p.ops.size());
  CHECK_THAT(hdr, Catch::Contains("static constexpr double kThreshold = 101.75;"));
  CHECK_THAT(hdr, Catch::Contains("static constexpr bool kInverse = true;"));
  CHECK_THAT(hdr, Catch::Contains("static constexpr unsigned kUsedPlanes = 0x03u;"));
  CHECK_THAT(hdr, Catch::Contains("static cv::Mat apply(const cv::Mat& frame);"));
  CHECK_THAT(hdr, Catch::Contains("static cv::Mat applyPlanes(const std::vector<cv::Mat>& planes);"));
  CHECK_THAT(hdr, Catch::Contains("static cv::Mat output(const std::vector<cv::Mat>& planes);"));
  // Only OpenCV, the standard library and the files of the export are included.
  const std::regex include("#include [<\"]([^>\"]+)[>\"]");
  for (const std::string* text : {&src, &hdr})
    for (auto it = std::sregex_iterator(text->begin(), text->end(), include); it != std::sregex_iterator(); ++it) {
      const std::string file = (*it)[1];
      INFO(file);
      CHECK((file.rfind("opencv2/", 0) == 0 || file == "cgpip_ops.hpp" || file == "BlueCupFilter.hpp" ||
             file.find('/') == std::string::npos));
      CHECK(file.find("cgpip/") == std::string::npos);
    }
}

TEST_CASE("genes and the threshold are printed so that they read back as the same double") {
  const double values[] = {0.1, 1.0 / 3.0, -254.99999999999997, 5.0, 1e-7, -0.0, 2.5e-300, 123.456789012345678};
  for (const double v : values) {
    INFO(v);
    const Genome g = genome({node("addc", 1, 1, {.p0 = v})}, std::abs(v) <= 255 ? std::abs(v) : 1.0);
    const GeneratedCode code = emit_filter(decode(g), {}, ExportTarget::plain);
    const std::string& src = code.source().text;
    const std::size_t at = src.find("cgpip::ops::addc(grey, ");
    REQUIRE(at != std::string::npos);
    const char* literal = src.c_str() + at + std::string("cgpip::ops::addc(grey, ").size();
    char* end = nullptr;
    CHECK(std::strtod(literal, &end) == v);
    CHECK(*end == ')');
    // A double literal, never an int one.
    CHECK(std::string(literal, static_cast<std::size_t>(end - literal)).find_first_of(".e") != std::string::npos);
    CHECK(literal_after(code.header().text, "kThreshold") == g.threshold);
  }
}

TEST_CASE("a program whose output is an input plane, and a program of another plane count") {
  const Genome g = genome({node("SKIP", 1, 1, {.p0 = 5})}, 30.0);
  const GeneratedCode code = emit_filter(decode(g), {}, ExportTarget::plain);
  CHECK_THAT(code.source().text, Catch::Contains("return saturation.clone();"));

  const Genome layers = genome({node("INP"), node("INP"), node("avg", 1, 2)}, 30.0, 5);
  const GeneratedCode c5 = emit_filter(decode(layers), {}, ExportTarget::plain);
  CHECK_THAT(c5.source().text, Catch::Contains("cgpip::ops::avg(plane1, plane0)"));
  CHECK_THAT(c5.header().text, Catch::Contains("kPlaneCount = 5;"));
  CHECK_THAT(c5.header().text, !Catch::Contains("apply(const cv::Mat& frame)"));  // no frame: 5 layers
  CHECK_THROWS_WITH(emit_filter(decode(layers), {}, ExportTarget::icvision), Catch::Contains("7 colour planes"));
}

TEST_CASE("a Type A filter returns the saturated output instead of a mask") {
  EmitOptions options;
  options.binary = false;
  const GeneratedCode code =
      emit_filter(decode(genome({node("smoothMedian", 1, 1, {.p1 = 5})})), options, ExportTarget::plain);
  CHECK_THAT(code.source().text, Catch::Contains("return cgpip::ops::saturate8(output(planes));"));
  CHECK_THAT(code.header().text, !Catch::Contains("kThreshold"));
}

namespace {

// The detector of the statement test above: three operations, inverted, ending in the global threshold.
Phenotype blue_cup_program(const EndpointGenes& endpoint) {
  Genome g = genome({node("INP"), node("INP"), node("gauss2", 1, 1, {.p1 = -4, .p2 = 6}), node("sub", 1, 3),
                     node("threshold", 1, 1, {.p0 = 12.5})},
                    101.75);
  g.endpoint = endpoint;
  return decode(g);
}

GeneratedCode blue_cup_code(const EndpointGenes& endpoint) {
  EmitOptions options;
  options.name = "blue cup";
  options.inverted = true;
  options.description = {"From best.json; a fixed test genome."};
  return emit_filter(blue_cup_program(endpoint), options, ExportTarget::plain);
}

}  // namespace

TEST_CASE("a global-threshold detector's code is byte for byte what it was before endpoints were genes") {
  // tests/data/codegen/global_threshold holds what the export emitted for this genome at the commit that made the
  // endpoint a gene, before the export knew of endpoints: exports of such detectors must not change.
  const std::filesystem::path golden = std::filesystem::path(CGPIP_SOURCE_DIR) / "tests/data/codegen/global_threshold";
  const GeneratedCode code = blue_cup_code(EndpointGenes{});
  REQUIRE(std::filesystem::exists(golden / "BlueCupFilter.hpp"));
  CHECK(code.header().text == file_text(golden / "BlueCupFilter.hpp"));
  CHECK(code.source().text == file_text(golden / "BlueCupFilter.cpp"));
  // What a reader of the diff would look for, should the files above ever be regenerated.
  CHECK_THAT(code.header().text, Catch::Contains("  static constexpr double kThreshold = 101.75;\n"
                                                 "  static constexpr bool kInverse = true;\n"));
  CHECK_THAT(code.source().text,
             Catch::Contains("  return cgpip::ops::binarize(output(planes), kThreshold, kInverse);\n"));
  for (const char* other : {"kBlockRadius", "kOffset", "otsu", "Otsu", "adaptive", "endpoint"}) {
    CHECK_THAT(code.header().text, !Catch::Contains(other));
    CHECK_THAT(code.source().text, !Catch::Contains(other));
  }
}

TEST_CASE("an Otsu or adaptive detector's code declares only the constants its endpoint reads and calls its mask") {
  SECTION("Otsu: no threshold constant, the mask chosen on each image") {
    const GeneratedCode code = blue_cup_code(EndpointGenes{EndpointKind::otsu, 8, 0});
    const std::string& hdr = code.header().text;
    INFO(hdr);
    CHECK_THAT(hdr, Catch::Contains("Otsu's\n  // threshold (with kInverse: at or below it)"));
    CHECK_THAT(hdr, Catch::Contains("chosen anew on each image"));
    CHECK_THAT(hdr, Catch::Contains("static constexpr bool kInverse = true;"));
    CHECK_THAT(hdr, !Catch::Contains("kThreshold"));
    CHECK_THAT(hdr, !Catch::Contains("kBlockRadius"));
    CHECK_THAT(code.source().text, Catch::Contains("  return cgpip::ops::otsu_mask(output(planes), kInverse);\n"));
    CHECK_THAT(code.source().text, !Catch::Contains("binarize"));
  }
  SECTION("adaptive: the block radius and offset genes, and the block's size in the comment") {
    const GeneratedCode code = blue_cup_code(EndpointGenes{EndpointKind::adaptive, 12, -3});
    const std::string& hdr = code.header().text;
    INFO(hdr);
    CHECK_THAT(hdr, Catch::Contains("static constexpr int kBlockRadius = 12;"));
    CHECK_THAT(hdr, Catch::Contains("static constexpr int kOffset = -3;"));
    CHECK_THAT(hdr, Catch::Contains("static constexpr bool kInverse = true;"));
    CHECK_THAT(hdr, Catch::Contains("25x25 pixels"));
    CHECK_THAT(hdr, !Catch::Contains("kThreshold"));
    CHECK_THAT(
        code.source().text,
        Catch::Contains("  return cgpip::ops::adaptive_mask(output(planes), kBlockRadius, kOffset, kInverse);\n"));
    CHECK_THAT(code.source().text, !Catch::Contains("binarize"));
  }
  SECTION("a Type A filter has no endpoint, whatever its genome says") {
    EmitOptions options;
    options.binary = false;
    const GeneratedCode code =
        emit_filter(blue_cup_program(EndpointGenes{EndpointKind::adaptive, 12, -3}), options, ExportTarget::plain);
    CHECK_THAT(code.header().text, !Catch::Contains("kBlockRadius"));
    CHECK_THAT(code.header().text, !Catch::Contains("kInverse"));
    CHECK_THAT(code.source().text, Catch::Contains("cgpip::ops::saturate8(output(planes))"));
  }
}

TEST_CASE("a detector exported with instances carries instances_runtime.hpp byte for byte and labels its mask") {
  const std::string runtime =
      file_text(std::filesystem::path(CGPIP_SOURCE_DIR) / "instances/include/cgpip/instances/instances_runtime.hpp");
  REQUIRE(runtime.size() > 1000);
  CHECK(std::string(instances_header_text()) == runtime);

  SECTION("without instances, nothing of them") {
    const GeneratedCode code = blue_cup_code(EndpointGenes{});
    CHECK(code.files.size() == 3);
    CHECK(code.instances_runtime() == nullptr);
    CHECK_THAT(code.header().text, !Catch::Contains("instances"));
    CHECK_THAT(code.source().text, !Catch::Contains("instances"));
  }

  for (const auto method :
       {cgpip::instances::InstanceMethod::components, cgpip::instances::InstanceMethod::watershed}) {
    const std::string name(cgpip::instances::to_string(method));
    SECTION("--instances " + name) {
      EmitOptions options;
      options.name = "blue cup";
      options.instances = method;
      for (const ExportTarget target : {ExportTarget::plain, ExportTarget::icvision}) {
        const GeneratedCode code = emit_filter(blue_cup_program(EndpointGenes{}), options, target);
        INFO(code.header().text << "\n" << code.source().text);
        REQUIRE(code.files.size() == 4);
        REQUIRE(code.instances_runtime() != nullptr);
        CHECK(code.instances_runtime()->name == kInstancesHeaderName);
        CHECK(code.instances_runtime()->text == runtime);
        CHECK_THAT(code.source().text,
                   Catch::Contains("#include \"cgpip_ops.hpp\"\n#include \"cgpip_instances.hpp\"\n"));
        CHECK_THAT(code.header().text, Catch::Contains("static cv::Mat instances(const cv::Mat& frame);"));
        CHECK_THAT(code.header().text,
                   Catch::Contains("static cv::Mat instancesFromPlanes(const std::vector<cv::Mat>& planes);"));
        CHECK_THAT(code.header().text, Catch::Contains("`cgpip apply --instances " + name + "`"));
        // The mask apply() returns, and nothing else, as `cgpip apply --instances` labels it.
        CHECK_THAT(code.source().text, Catch::Contains("cgpip::instances::runtime::label_instances(apply(frame), "
                                                       "cgpip::instances::InstanceMethod::" +
                                                       name + ");"));
        CHECK_THAT(code.source().text,
                   Catch::Contains("cgpip::instances::runtime::label_instances(applyPlanes(planes), "
                                   "cgpip::instances::InstanceMethod::" +
                                   name + ");"));
      }
    }
  }

  SECTION("a program of 5 layers has no frame entry, so only instancesFromPlanes") {
    EmitOptions options;
    options.instances = cgpip::instances::InstanceMethod::watershed;
    const GeneratedCode code = emit_filter(decode(genome({node("INP"), node("INP"), node("avg", 1, 2)}, 30.0, 5)),
                                           options, ExportTarget::plain);
    CHECK_THAT(code.header().text, !Catch::Contains("instances(const cv::Mat& frame)"));
    CHECK_THAT(code.header().text, Catch::Contains("instancesFromPlanes("));
  }

  SECTION("a filter (Type A) makes no mask, so it has no instances") {
    EmitOptions options;
    options.binary = false;
    options.instances = cgpip::instances::InstanceMethod::components;
    CHECK_THROWS_WITH(emit_filter(blue_cup_program(EndpointGenes{}), options, ExportTarget::plain),
                      Catch::Contains("mask"));
  }
}
