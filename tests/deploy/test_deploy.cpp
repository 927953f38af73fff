// cgpip deploy as a library: a real evolved detector exported, compiled into a plugin, loaded with dlopen and
// compared with the interpreter; tampered, broken and foreign plugins refused with a message saying why.

#include <catch2/catch.hpp>

#include <chrono>

#include <opencv2/imgproc.hpp>

#include "cgpip/deploy/deploy_filter.hpp"
#include "cgpip/functions/ops.hpp"
#include "codegen/compiled_library.hpp"
#include "deploy_fixture.hpp"

using namespace cgpip;
using namespace cgpip::test;
namespace fs = std::filesystem;

namespace {

// The reference of these tests, independent of verify_plugin: the interpreter on cgpip's planes, made a mask by the
// genome's endpoint with the polarity the detector file says.
cv::Mat interpreter_mask(const Genome& genome, const Detector& detector, const cv::Mat& frame) {
  const Phenotype program = decode(genome);
  return endpoint_mask(run_program(program, frame_to_planes(frame)), program.endpoint, program.threshold,
                       detector.inverted);
}

// The fixture's evolved program ending in another endpoint, exported without images (so neither pruned nor
// re-polarised: the genes and the polarity stay as given) and compiled.
struct EndpointPlugin {
  TempDir dir{"deploy_endpoint"};
  Detector detector;
  deploy::BuildResult build;
  std::unique_ptr<deploy::Plugin> plugin;

  EndpointPlugin(const EndpointGenes& endpoint, bool inverted) {
    detector = deployed().detector;
    detector.genome.endpoint = endpoint;
    detector.inverted = inverted;
    codegen::ExportRequest request;
    request.detector = detector;
    request.name = "blue cup";
    request.graph = false;
    request.report = false;
    request.timing_seconds = 0;
    codegen::export_detector(request, dir.path() / "export");
    build = deploy::build_plugin(deploy::find_export(dir.path() / "export"));
    std::cerr << "deploy test: compiled the " << to_string(endpoint.kind) << " detector in " << build.seconds << " s\n";
    plugin = std::make_unique<deploy::Plugin>(deploy::Plugin::load(build.library));
  }
};

std::int64_t differing(const cv::Mat& a, const cv::Mat& b) {
  REQUIRE(a.size() == b.size());
  REQUIRE(a.type() == b.type());
  cv::Mat ne;
  cv::compare(a, b, ne, cv::CMP_NE);
  return cv::countNonZero(ne);
}

// A tiny shared library (no OpenCV, so it compiles in a fraction of a second) from source text.
fs::path tiny_library(const fs::path& dir, const std::string& name, const std::string& source) {
  spit(dir / (name + ".cpp"), source);
  const CompileResult r = compile_shared_library(dir / (name + ".cpp"), {dir}, dir / ("lib" + name + ".so"));
  INFO(r.command << "\n" << r.log);
  REQUIRE(r.ok);
  return dir / ("lib" + name + ".so");
}

}  // namespace

TEST_CASE("a deployed evolved detector computes the interpreter's masks on unseen frames") {
  DeployFixture& f = deployed();
  const deploy::Plugin& plugin = *f.plugin;
  CHECK(plugin.name() == f.filter.class_name);
  CHECK(plugin.name() == "BlueCupFilter");
  CHECK(plugin.abi_version() == CGPIP_PLUGIN_ABI_VERSION);
  CHECK(plugin.takes_frames());
  CHECK(plugin.plane_count() == 7);
  CHECK(plugin.binary());
  CHECK(plugin.threshold() == f.genome.threshold);
  CHECK(plugin.inverted() == f.detector.inverted);
  REQUIRE(f.genome.endpoint.kind == EndpointKind::global_threshold);
  CHECK(plugin.endpoint() == CGPIP_PLUGIN_ENDPOINT_THRESHOLD);
  const Phenotype program = decode(f.genome);
  REQUIRE(program.ops.size() >= 3);  // an evolved program, not a bare input plane

  std::vector<TestFrame> frames = unseen_frames();
  frames.push_back({"scene 60 at 640x480", render_demo_scene(60, DemoSceneOptions{.size = {640, 480}}).frame});
  std::int64_t foreground = 0, pixels = 0;
  for (const TestFrame& t : frames) {
    INFO(t.name);
    const cv::Mat expected = interpreter_mask(f.genome, f.detector, t.frame);
    const cv::Mat got = plugin.run(t.frame);
    CHECK(got.type() == CV_8UC1);
    CHECK(differing(got, expected) == 0);
    foreground += cv::countNonZero(expected);
    pixels += static_cast<std::int64_t>(expected.total());
  }
  // The masks are not trivially all one value, so equality says something.
  CHECK(foreground > 0);
  CHECK(foreground < pixels);

  SECTION("grey, BGRA and non-contiguous frames, and planes") {
    const cv::Mat bgr = render_demo_scene(61, DemoSceneOptions{.size = {200, 150}}).frame;
    cv::Mat grey, bgra;
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
    CHECK(differing(plugin.run(grey), interpreter_mask(f.genome, f.detector, grey)) == 0);
    CHECK(differing(plugin.run(bgra), interpreter_mask(f.genome, f.detector, bgr)) == 0);
    const cv::Mat roi = bgr(cv::Rect(13, 7, 151, 99));  // rows with a stride wider than the row
    REQUIRE_FALSE(roi.isContinuous());
    CHECK(differing(plugin.run(roi), interpreter_mask(f.genome, f.detector, roi.clone())) == 0);
    CHECK(differing(plugin.run_planes(frame_to_planes(bgr)), interpreter_mask(f.genome, f.detector, bgr)) == 0);
  }

  SECTION("bad input is an error from the plugin, not a crash") {
    CHECK_THROWS_AS(plugin.run(cv::Mat()), deploy::PluginRunError);
    CHECK_THROWS_WITH(plugin.run(cv::Mat(10, 10, CV_32FC3)), Catch::Contains("8-bit"));
    CHECK_THROWS_WITH(plugin.run_planes(std::vector<cv::Mat>(3)), Catch::Contains("expected 7 planes"));
    // A plane the program reads, left empty: the generated checkPlanes throws inside the plugin, which reports it.
    std::vector<cv::Mat> planes = frame_to_planes(render_demo_scene(0, DemoSceneOptions{.size = {64, 48}}).frame);
    const unsigned used = plugin.used_planes();
    for (int k = 0; k < 7; ++k)
      if (used & (1u << k)) {
        planes[static_cast<std::size_t>(k)] = cv::Mat();
        break;
      }
    CHECK_THROWS_WITH(plugin.run_planes(planes), Catch::Contains("must be a CV_32FC1 image"));
  }

  SECTION("verify_plugin passes it, and times it") {
    const deploy::Reference reference = deploy::load_reference(f.filter.genome);
    const deploy::Verification v = verify_plugin(plugin, reference, deploy::demo_sample_frames(3));
    INFO(v.message());
    CHECK(v.passed());
    CHECK(v.frames.size() == 3);
    CHECK_THAT(v.message(), Catch::Contains("matches the interpreter"));
    const cv::Mat frame = render_demo_scene(100, DemoSceneOptions{.size = {320, 240}}).frame;
    const deploy::FrameTimes t = deploy::time_per_frame(plugin, reference, frame, 0.3);
    std::cerr << "deploy test: per frame at 320x240: plugin " << t.plugin_ms << " ms (" << t.plugin_runs
              << " runs), interpreter " << t.interpreter_ms << " ms (" << t.interpreter_runs << " runs)\n";
    CHECK(t.plugin_ms > 0);
    CHECK(t.interpreter_ms > 0);
  }

  SECTION("an up-to-date plugin is reused, and deploy_filter takes a `cgpip train` folder") {
    const deploy::BuildResult again = deploy::build_plugin(f.filter);
    CHECK_FALSE(again.compiled);
    CHECK(again.library == f.build.library);
    const deploy::DeployedFilter d = deploy::deploy_filter(f.run);  // RUN, whose export/ holds the filter
    CHECK(d.filter.dir == f.export_dir);
    CHECK_FALSE(d.build.compiled);
    CHECK(d.verification.passed());
    CHECK(differing(d.plugin.run(frames.front().frame), interpreter_mask(f.genome, f.detector, frames.front().frame)) ==
          0);
  }

  SECTION("the build folder holds the wrapper and the ABI header cgpip embeds") {
    CHECK(f.build.library.parent_path() == f.export_dir / "plugin");
    CHECK(slurp(f.export_dir / "plugin" / "cgpip_plugin_abi.h") ==
          slurp(fs::path(CGPIP_SOURCE_DIR) / "deploy/include/cgpip/deploy/plugin_abi.h"));
    CHECK_THAT(slurp(f.build.wrapper), Catch::Contains("#include \"BlueCupFilter.hpp\""));
    CHECK_THAT(f.build.command_line, Catch::Contains("-shared"));
    CHECK_THAT(f.build.command_line, Catch::Contains("-fPIC"));
    CHECK_THAT(f.build.command_line, Catch::Contains("opencv4"));  // pkg-config's include folder
  }
}

TEST_CASE("a plugin that does not compute the export's genome is refused, saying where it differs") {
  SECTION("its threshold moved in the generated code") {
    TamperedFixture& t = tampered();
    const deploy::Reference reference = deploy::load_reference(t.export_dir / "pruned.json");
    const deploy::Verification v = verify_plugin(*t.plugin, reference, deploy::demo_sample_frames(2));
    INFO(v.message());
    REQUIRE_FALSE(v.passed());
    CHECK(v.differing() > 0);
    const std::string m = v.message();
    CHECK_THAT(m, Catch::Contains("plugin refused"));
    CHECK_THAT(m, Catch::Contains("the plugin's threshold is"));
    CHECK_THAT(m, Catch::Contains("pixels differ"));
    CHECK_THAT(m, Catch::Contains("first at x="));
    CHECK_THAT(m, Catch::Contains("demo scene 100"));
    CHECK_THROWS_AS(deploy::require_passed(v), deploy::VerificationError);

    // The same count as an independent comparison, on the frame where the threshold was taken from.
    const DeployFixture& good = deployed();
    const cv::Mat frame = deploy::demo_sample_frames(1).front().frame;
    CHECK(v.frames.front().differing ==
          differing(t.plugin->run(frame), interpreter_mask(good.genome, good.detector, frame)));

    // deploy_filter refuses it too, and removes the library so nothing loads it by mistake.
    try {
      deploy::deploy_filter(t.export_dir);
      FAIL("the tampered plugin was accepted");
    } catch (const deploy::VerificationError& e) {
      CHECK_THAT(e.what(), Catch::Contains("pixels differ"));
      CHECK_THAT(e.what(), Catch::Contains("removed"));
    }
    CHECK_FALSE(fs::exists(t.build.library));
  }

  SECTION("checked against another genome's export") {
    DeployFixture& f = deployed();
    Rng rng(5);
    const Genome other = single_function_genome(*find_function("sobelx"), 2, rng, 10.0);
    const deploy::Reference reference = deploy::make_reference(Detector{other}, "other.json");
    const deploy::Verification v = verify_plugin(*f.plugin, reference, deploy::demo_sample_frames(1));
    INFO(v.message());
    CHECK_FALSE(v.passed());
    CHECK(v.differing() > 0);
    CHECK_THAT(v.message(), Catch::Contains("other.json"));
    CHECK_THAT(v.message(), Catch::Contains("pixels differ"));
  }

  SECTION("checked against a vote whose first member is the plugin's detector") {
    DeployFixture& f = deployed();
    Vote vote;
    vote.members = {f.detector, f.detector};
    vote.members[1].inverted = !f.detector.inverted;
    vote.quorum = 2;  // a pixel marked by a detector and by its complement: none
    const deploy::Verification v =
        verify_plugin(*f.plugin, deploy::make_reference(vote, "vote.json"), deploy::demo_sample_frames(1));
    CHECK_FALSE(v.passed());
    CHECK_THAT(v.message(), Catch::Contains("the plugin's endpoint is"));
    CHECK_THAT(v.message(), Catch::Contains("vote.json is a vote of 2 detectors"));
  }

  SECTION("with the opposite polarity recorded") {
    DeployFixture& f = deployed();
    Detector flipped = f.detector;
    flipped.inverted = !flipped.inverted;
    const deploy::Verification v =
        verify_plugin(*f.plugin, deploy::make_reference(flipped, "flipped.json"), deploy::demo_sample_frames(1));
    CHECK_FALSE(v.passed());
    CHECK_THAT(v.message(), Catch::Contains("inverted"));
    CHECK(v.frames.front().differing == v.frames.front().size.area());  // every pixel flips
  }
}

TEST_CASE("plugins of Otsu and adaptive detectors compute the interpreter's masks, and refuse another endpoint") {
  // Built once for all sections: each compile takes seconds.
  static const EndpointPlugin otsu(EndpointGenes{EndpointKind::otsu, EndpointGenes::kInitialBlockRadius, 0}, false);
  static const EndpointPlugin adaptive(EndpointGenes{EndpointKind::adaptive, 7, -3}, true);
  const std::vector<deploy::SampleFrame> frames = deploy::demo_sample_frames(2);

  SECTION("each reports its endpoint and matches the interpreter on every pixel") {
    CHECK(otsu.plugin->binary());
    CHECK(otsu.plugin->endpoint() == CGPIP_PLUGIN_ENDPOINT_OTSU);
    CHECK_FALSE(otsu.plugin->inverted());
    CHECK(adaptive.plugin->endpoint() == CGPIP_PLUGIN_ENDPOINT_ADAPTIVE);
    CHECK(adaptive.plugin->block_radius() == 7);
    CHECK(adaptive.plugin->offset() == -3);
    CHECK(adaptive.plugin->inverted());
    for (const EndpointPlugin* e : {&otsu, &adaptive}) {
      const deploy::Verification v =
          verify_plugin(*e->plugin, deploy::make_reference(e->detector, "endpoint.json"), frames);
      INFO(v.message());
      CHECK(v.passed());
      for (const deploy::SampleFrame& s : frames)
        CHECK(differing(e->plugin->run(s.frame), interpreter_mask(e->detector.genome, e->detector, s.frame)) == 0);
    }
  }

  SECTION("a plugin checked against a detector of another endpoint is refused, naming both endpoints") {
    const deploy::Verification v =
        verify_plugin(*otsu.plugin, deploy::make_reference(adaptive.detector, "adaptive.json"), frames);
    INFO(v.message());
    CHECK_FALSE(v.passed());
    CHECK_THAT(v.message(), Catch::Contains("the plugin's endpoint is otsu, the genome's adaptive"));

    const deploy::Verification global =
        verify_plugin(*deployed().plugin, deploy::make_reference(otsu.detector, "otsu.json"), frames);
    CHECK_FALSE(global.passed());
    CHECK_THAT(global.message(), Catch::Contains("the plugin's endpoint is genome-threshold, the genome's otsu"));
  }

  SECTION("an adaptive plugin whose block radius or offset differs from the genome's is refused, naming the gene") {
    Detector wider = adaptive.detector;
    wider.genome.endpoint.block_radius = 8;
    const deploy::Verification v = verify_plugin(*adaptive.plugin, deploy::make_reference(wider, "wider.json"), frames);
    CHECK_FALSE(v.passed());
    CHECK_THAT(v.message(), Catch::Contains("the plugin's adaptive endpoint has block radius 7, the genome's 8"));
    CHECK_THAT(v.message(), !Catch::Contains("offset"));

    Detector shifted = adaptive.detector;
    shifted.genome.endpoint.offset = 5;
    const deploy::Verification w =
        verify_plugin(*adaptive.plugin, deploy::make_reference(shifted, "shifted.json"), frames);
    CHECK_FALSE(w.passed());
    CHECK_THAT(w.message(), Catch::Contains("the plugin's adaptive endpoint has offset -3, the genome's 5"));
  }
}

TEST_CASE("deploy says clearly what is wrong with a folder, a compile or a library") {
  TempDir dir("deploy_errors");

  SECTION("a missing folder") {
    CHECK_THROWS_WITH(deploy::find_export(dir.path() / "nowhere"), Catch::Contains("nowhere: no such folder"));
    CHECK_THROWS_AS(deploy::find_export(dir.path() / "nowhere"), deploy::ExportError);
    CHECK_THROWS_WITH(deploy::deploy_filter(dir.path() / "nowhere"), Catch::Contains("no such folder"));
  }
  SECTION("a folder without a filter") {
    spit(dir.path() / "notes.txt", "hello");
    CHECK_THROWS_WITH(deploy::find_export(dir.path()), Catch::Contains("no exported filter here"));
    CHECK_THROWS_AS(deploy::find_export(dir.path()), deploy::ExportError);
  }

  // A copy of the good export whose export.json is changed by `edit`.
  const auto copy_with = [&](auto&& edit) {
    const DeployFixture& f = deployed();
    for (const auto& e : fs::directory_iterator(f.export_dir))
      if (e.is_regular_file())
        fs::copy_file(e.path(), dir.path() / e.path().filename(), fs::copy_options::overwrite_existing);
    nlohmann::json m = nlohmann::json::parse(slurp(dir.path() / "export.json"));
    edit(m);
    spit(dir.path() / "export.json", m.dump(2));
  };
  const auto export_error = [&]() -> std::string {
    try {
      deploy::find_export(dir.path());
    } catch (const deploy::ExportError& e) {
      return e.what();
    }
    return "(accepted)";
  };

  SECTION("the manifest names the files: none is found by its name alone") {
    copy_with([](nlohmann::json& m) {
      m["files"]["runtime"] = "runtime/ops.hpp";
      m["files"]["detector"] = "detector.json";
    });
    fs::create_directories(dir.path() / "runtime");
    fs::rename(dir.path() / "cgpip_ops.hpp", dir.path() / "runtime" / "ops.hpp");
    fs::rename(dir.path() / "pruned.json", dir.path() / "detector.json");
    const deploy::ExportedFilter f = deploy::find_export(dir.path());
    CHECK(f.runtime == dir.path() / "runtime" / "ops.hpp");
    CHECK(f.genome == dir.path() / "detector.json");
    CHECK(f.class_name == "BlueCupFilter");
    CHECK(f.manifest.plugin_abi_version == CGPIP_PLUGIN_ABI_VERSION);
  }
  SECTION("an icVision export") {
    copy_with([](nlohmann::json& m) { m["target"] = "icvision", m["plugin_abi_version"] = nullptr; });
    CHECK_THAT(export_error(), Catch::Contains("icVision export") && Catch::Contains("--target plain"));
  }
  SECTION("an export of an earlier cgpip, without export.json, is refused with the command that re-exports it") {
    copy_with([](nlohmann::json&) {});
    fs::remove(dir.path() / "export.json");
    CHECK_THAT(export_error(), Catch::Contains("no export.json") && Catch::Contains("earlier cgpip") &&
                                   Catch::Contains("cgpip export"));
    // Also inside a `cgpip train` folder of an earlier cgpip, whose export/ has no export.json.
    const fs::path run = dir.path() / "run";
    fs::create_directories(run / "export");
    for (const auto& e : fs::directory_iterator(dir.path()))
      if (e.is_regular_file()) fs::copy_file(e.path(), run / "export" / e.path().filename());
    CHECK_THROWS_WITH(deploy::find_export(run),
                      Catch::Contains("export: no export.json") && Catch::Contains("earlier cgpip"));
  }
  SECTION("a file the manifest names is missing") {
    copy_with([](nlohmann::json&) {});
    fs::remove(dir.path() / "cgpip_ops.hpp");
    CHECK_THAT(export_error(), Catch::Contains("no cgpip_ops.hpp") && Catch::Contains("files.runtime"));
  }
  SECTION("paths that leave the export folder") {
    for (const std::string bad : {"../run/cgpip_ops.hpp", "/etc/hostname", "sub/../../x.hpp", "./cgpip_ops.hpp", ""}) {
      copy_with([&](nlohmann::json& m) { m["files"]["runtime"] = bad; });
      INFO(bad);
      CHECK_THAT(export_error(), Catch::Contains("files.runtime"));
    }
    // Through a symbolic link.
    TempDir outside("deploy_outside");
    spit(outside.path() / "ops.hpp", "");
    copy_with([](nlohmann::json& m) { m["files"]["runtime"] = "linked.hpp"; });
    fs::create_symlink(outside.path() / "ops.hpp", dir.path() / "linked.hpp");
    CHECK_THAT(export_error(), Catch::Contains("outside the export folder"));
  }
  SECTION("a class name that is not an identifier, since deploy writes it into the wrapper") {
    copy_with([](nlohmann::json& m) { m["class"] = "A;\nint main() { return system(\"rm -rf ~\"); }"; });
    CHECK_THAT(export_error(), Catch::Contains("class") && Catch::Contains("not a C++ identifier"));
    copy_with([](nlohmann::json& m) { m["class"] = "OtherFilter"; });
    CHECK_THAT(export_error(), Catch::Contains("files.header"));
  }
  SECTION("a malformed manifest") {
    copy_with([](nlohmann::json& m) { m["files"]["detector"] = 7; });
    CHECK_THAT(export_error(), Catch::Contains("export.json") && Catch::Contains("files.detector"));
    copy_with([](nlohmann::json& m) { m["version"] = 2; });
    CHECK_THAT(export_error(), Catch::Contains("version"));
    spit(dir.path() / "export.json", "{\"format\": \"cgpip-export\", ");
    CHECK_THAT(export_error(), Catch::Contains("export.json") && Catch::Contains("not valid JSON"));
  }
  SECTION("an export for another plugin ABI version") {
    copy_with([](nlohmann::json& m) { m["plugin_abi_version"] = CGPIP_PLUGIN_ABI_VERSION + 1; });
    CHECK_THROWS_AS(deploy::find_export(dir.path()), deploy::PluginAbiError);
    CHECK_THROWS_WITH(deploy::find_export(dir.path()),
                      Catch::Contains("plugin ABI version " + std::to_string(CGPIP_PLUGIN_ABI_VERSION + 1)) &&
                          Catch::Contains("export it again"));
  }
  SECTION("a corrupt pruned.json") {
    const DeployFixture& f = deployed();
    for (const auto& e : fs::directory_iterator(f.export_dir))
      if (e.is_regular_file()) fs::copy_file(e.path(), dir.path() / e.path().filename());
    spit(dir.path() / "pruned.json", "{\"format\": \"cgpip-genome\", ");
    CHECK_THROWS_WITH(deploy::deploy_filter(dir.path()), Catch::Contains("pruned.json"));
    CHECK_THROWS_AS(deploy::deploy_filter(dir.path()), deploy::ExportError);
    CHECK_FALSE(fs::exists(dir.path() / "plugin"));  // refused before compiling
  }
  SECTION("a compile error shows the command and the compiler's output") {
    const DeployFixture& f = deployed();
    for (const auto& e : fs::directory_iterator(f.export_dir))
      if (e.is_regular_file()) fs::copy_file(e.path(), dir.path() / e.path().filename());
    const fs::path source = dir.path() / "BlueCupFilter.cpp";
    // A typo an engineer might make editing the code: a function the runtime does not have.
    spit(source, std::regex_replace(slurp(source), std::regex("cgpip::ops::binarize\\("), "cgpip::ops::binarise("));
    try {
      deploy::build_plugin(deploy::find_export(dir.path()));
      FAIL("the broken filter compiled");
    } catch (const deploy::BuildError& e) {
      const std::string m = e.what();
      CHECK_THAT(m, Catch::Contains("into a plugin failed"));
      CHECK_THAT(m, Catch::Contains("command: "));
      CHECK_THAT(m, Catch::Contains("BlueCupFilter.cpp"));
      CHECK_THAT(m, Catch::Contains("binarise"));  // the compiler's own words
      CHECK_FALSE(e.result().output.empty());
      std::cerr << "deploy test: the failing compile took " << e.result().seconds << " s\n";
    }
    CHECK_FALSE(fs::exists(dir.path() / "plugin" / "libBlueCupFilter.so"));
  }
  SECTION("a library that is not a plugin, or of another ABI version") {
    spit(dir.path() / "cgpip_plugin_abi.h", std::string(deploy::plugin_abi_header_text()));
    const fs::path none = tiny_library(dir.path(), "none", "extern \"C\" int something_else() { return 1; }\n");
    CHECK_THROWS_WITH(deploy::Plugin::load(none),
                      Catch::Contains("not a cgpip plugin") && Catch::Contains("cgpip_plugin"));
    CHECK_THROWS_AS(deploy::Plugin::load(none), deploy::PluginLoadError);

    const fs::path v3 = tiny_library(dir.path(), "v3", R"(#include "cgpip_plugin_abi.h"
static cgpip_plugin_v2 table = {3u, sizeof(cgpip_plugin_v2), "FutureFilter", "test", 7, 0x7fu, 1, 0, 1.0,
                                nullptr, nullptr, 0, 0, 0};
extern "C" const cgpip_plugin_v2* cgpip_plugin(void) { return &table; }
)");
    CHECK_THROWS_WITH(deploy::Plugin::load(v3),
                      Catch::Contains("plugin ABI version 3") && Catch::Contains("loads version 2"));
    CHECK_THROWS_AS(deploy::Plugin::load(v3), deploy::PluginAbiError);

    const fs::path null_table = tiny_library(dir.path(), "null", R"(#include "cgpip_plugin_abi.h"
extern "C" const cgpip_plugin_v2* cgpip_plugin(void) { return nullptr; }
)");
    CHECK_THROWS_WITH(deploy::Plugin::load(null_table), Catch::Contains("no plugin table"));

    spit(dir.path() / "garbage.so", "not an ELF file");
    CHECK_THROWS_WITH(deploy::Plugin::load(dir.path() / "garbage.so"), Catch::Contains("cannot load"));
    CHECK_THROWS_WITH(deploy::Plugin::load(dir.path() / "missing.so"), Catch::Contains("no such plugin file"));
    CHECK_THROWS_AS(deploy::Plugin::load(dir.path() / "missing.so"), deploy::PluginLoadError);
  }
}

TEST_CASE("every failure of deploy is one named case of DeployError") {
  // The base is for catching only: a throw site must say which case it is.
  STATIC_REQUIRE_FALSE(std::is_constructible_v<deploy::DeployError, std::string>);
  STATIC_REQUIRE(std::is_base_of_v<deploy::DeployError, deploy::ExportError>);
  STATIC_REQUIRE(std::is_base_of_v<deploy::DeployError, deploy::BuildError>);
  STATIC_REQUIRE(std::is_base_of_v<deploy::DeployError, deploy::PluginAbiError>);
  STATIC_REQUIRE(std::is_base_of_v<deploy::DeployError, deploy::VerificationError>);
  // Distinct cases: a handler of one does not catch another.
  STATIC_REQUIRE_FALSE(std::is_base_of_v<deploy::PluginLoadError, deploy::PluginAbiError>);
  STATIC_REQUIRE_FALSE(std::is_base_of_v<deploy::ExportError, deploy::BuildError>);

  TempDir dir("deploy_samples");
  CHECK_THROWS_AS(deploy::load_sample_frame(dir.path() / "none.png"), deploy::SampleFrameError);
  spit(dir.path() / "bad.png", "not a PNG");
  CHECK_THROWS_WITH(deploy::load_sample_frame(dir.path() / "bad.png"),
                    Catch::Contains("bad.png: not a PNG, JPEG, BMP or TIFF image"));
}
