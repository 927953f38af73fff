// export.json (codegen/export_manifest.hpp): written and read back, every field checked, no path out of the folder.

#include <catch2/catch.hpp>

#include <functional>

#include "support/error_message.hpp"

#include <filesystem>
#include <fstream>

#include "cgpip/codegen/export_manifest.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip;
using namespace cgpip::codegen;
using namespace cgpip::test;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

ExportManifest example() {
  ExportManifest m;
  m.class_name = "BlueCupFilter";
  m.target = ExportTarget::plain;
  m.files.header = "BlueCupFilter.hpp";
  m.files.source = "BlueCupFilter.cpp";
  m.files.runtime = "cgpip_ops.hpp";
  m.files.detector = "pruned.json";
  m.files.graph = "graph.svg";
  m.plugin_abi_version = 2;
  m.endpoint = EndpointGenes{EndpointKind::adaptive, 12, -3};
  m.before = ExportScores{{0.25, 0.75, std::nullopt}, ScoreSummary{0.5, 0.5, std::nullopt}};
  m.after = ExportScores{{0.25, -0.75, std::nullopt}, std::nullopt};
  return m;
}

std::string error_of(const json& j) {
  return test::error_message<ExportManifestError>([&] { manifest_from_json(j); });
}

}  // namespace

TEST_CASE("an export manifest round-trips, in the documented layout") {
  const ExportManifest m = example();
  const json j = manifest_to_json(m);
  CHECK(j["format"] == "cgpip-export");
  CHECK(j["version"] == 1);
  CHECK(j["class"] == "BlueCupFilter");
  CHECK(j["target"] == "plain");
  CHECK(j["files"]["runtime"] == "cgpip_ops.hpp");
  CHECK(j["files"]["report"].is_null());
  CHECK(j["scores"]["after"]["validation"].is_null());
  CHECK(j["scores"]["before"]["training"]["mcc"] == 0.75);
  const ExportManifest back = manifest_from_json(json::parse(j.dump()));
  CHECK(back.class_name == m.class_name);
  CHECK(back.target == m.target);
  CHECK(back.files.header == m.files.header);
  CHECK(back.files.detector == m.files.detector);
  CHECK(back.files.graph == m.files.graph);
  CHECK_FALSE(back.files.report);
  CHECK(back.plugin_abi_version == m.plugin_abi_version);
  CHECK(j["endpoint"] == json({{"kind", "adaptive"}, {"block_radius", 12}, {"offset", -3}}));
  CHECK(back.endpoint == m.endpoint);
  CHECK(back.before == m.before);
  CHECK(back.after == m.after);

  TempDir dir("manifest");
  save_manifest(dir.path(), m);
  CHECK(fs::is_regular_file(dir.path() / "export.json"));
  CHECK(load_manifest(dir.path()).after == m.after);
}

TEST_CASE("the manifest records the endpoint, and one written before endpoints were genes reads as global threshold") {
  ExportManifest m = example();
  for (const EndpointKind kind : {EndpointKind::global_threshold, EndpointKind::otsu, EndpointKind::adaptive}) {
    m.endpoint = EndpointGenes{kind, 5, 7};
    const json j = manifest_to_json(m);
    CHECK(j["endpoint"]["kind"] == std::string(to_string(kind)));
    CHECK(manifest_from_json(j).endpoint == m.endpoint);
  }
  m.endpoint.reset();  // a filter (Type A) makes no mask
  CHECK(manifest_to_json(m)["endpoint"].is_null());
  CHECK_FALSE(manifest_from_json(manifest_to_json(m)).endpoint);
  json old = manifest_to_json(example());
  old.erase("endpoint");
  old["plugin_abi_version"] = 1u;  // as a file holds it
  const ExportManifest back = manifest_from_json(old);
  REQUIRE(back.endpoint);
  CHECK(*back.endpoint == EndpointGenes{});
  CHECK(back.endpoint->kind == EndpointKind::global_threshold);
}

TEST_CASE("the manifest records the instance method, and one written before exports labelled instances reads as off") {
  ExportManifest m = example();
  CHECK(manifest_to_json(m)["instances"].is_null());
  CHECK(manifest_to_json(m)["files"]["instances"].is_null());
  CHECK_FALSE(manifest_from_json(manifest_to_json(m)).instances);
  for (const auto method :
       {cgpip::instances::InstanceMethod::components, cgpip::instances::InstanceMethod::watershed}) {
    m.instances = method;
    m.files.instances = "cgpip_instances.hpp";
    const json j = manifest_to_json(m);
    CHECK(j["instances"] == std::string(cgpip::instances::to_string(method)));
    CHECK(j["files"]["instances"] == "cgpip_instances.hpp");
    TempDir dir("manifest_instances");
    save_manifest(dir.path(), m);
    const ExportManifest back = load_manifest(dir.path());
    CHECK(back.instances == method);
    CHECK(back.files.instances == m.files.instances);
  }
  json old = manifest_to_json(example());
  old.erase("instances");
  old["files"].erase("instances");
  const ExportManifest back = manifest_from_json(old);
  CHECK_FALSE(back.instances);
  CHECK_FALSE(back.files.instances);
}

TEST_CASE("the manifest records a vote, which has no one endpoint, and one written before votes reads as none") {
  ExportManifest m = example();
  CHECK(manifest_to_json(m)["vote"].is_null());
  CHECK_FALSE(manifest_from_json(manifest_to_json(m)).vote);
  m.endpoint.reset();
  m.vote = ManifestVote{4, 2};
  m.instances = cgpip::instances::InstanceMethod::watershed;
  m.files.instances = "cgpip_instances.hpp";
  const json j = manifest_to_json(m);
  CHECK(j["vote"] == json({{"members", 4}, {"quorum", 2}}));
  CHECK(j["endpoint"].is_null());
  const ExportManifest back = manifest_from_json(j);
  CHECK(back.vote == m.vote);
  CHECK(back.instances == m.instances);  // a vote makes masks, so they may be split
  json old = manifest_to_json(example());
  old.erase("vote");
  CHECK_FALSE(manifest_from_json(old).vote);

  const auto refused = [&](const std::function<void(json&)>& spoil) {
    json bad = j;
    spoil(bad);
    return error_of(bad);
  };
  CHECK_THAT(refused([](json& b) { b["vote"]["members"] = 1; }), Catch::Contains("vote.members: 1, expected 2..16"));
  CHECK_THAT(refused([](json& b) { b["vote"]["members"] = 17; }), Catch::Contains("vote.members: 17"));
  CHECK_THAT(refused([](json& b) { b["vote"]["quorum"] = 5; }), Catch::Contains("vote.quorum: 5, expected 1..4"));
  CHECK_THAT(refused([](json& b) { b["vote"]["quorum"] = 0; }), Catch::Contains("vote.quorum: 0"));
  CHECK_THAT(refused([](json& b) { b["vote"]["weights"] = 1; }), Catch::Contains("vote"));
  CHECK_THAT(refused([](json& b) { b["vote"] = "four"; }), Catch::Contains("vote: expected an object or null"));
  CHECK_THAT(refused([](json& b) {
               b["endpoint"] = {{"kind", "otsu"}, {"block_radius", 8}, {"offset", 0}};
             }),
             Catch::Contains("a vote's members each have their own"));
}

TEST_CASE("every bad manifest field is refused with its name") {
  const json good = manifest_to_json(example());
  REQUIRE(error_of(good).empty());
  auto with = [&](auto&& change) {
    json j = good;
    change(j);
    return error_of(j);
  };
  using Catch::Contains;
  CHECK_THAT(error_of(json::array()), Contains("top level"));
  CHECK_THAT(with([](json& j) { j["format"] = "cgpip-genome"; }), Contains("format"));
  CHECK_THAT(with([](json& j) { j.erase("format"); }), Contains("format") && Contains("missing"));
  CHECK_THAT(with([](json& j) { j["version"] = 2; }), Contains("version") && Contains("re-export"));
  CHECK_THAT(with([](json& j) { j["version"] = "1"; }), Contains("version"));
  CHECK_THAT(with([](json& j) { j["class"] = 5; }), Contains("class"));
  CHECK_THAT(with([](json& j) { j["class"] = "Blue Cup"; }), Contains("class") && Contains("identifier"));
  CHECK_THAT(with([](json& j) { j["class"] = "9Filter"; }), Contains("class"));
  CHECK_THAT(with([](json& j) { j["class"] = std::string(200, 'A'); }), Contains("class"));
  CHECK_THAT(with([](json& j) { j["target"] = "yarp"; }), Contains("target"));
  CHECK_THAT(with([](json& j) { j["files"] = "all"; }), Contains("files") && Contains("object"));
  for (const char* role : {"header", "source", "runtime", "detector"}) {
    INFO(role);
    CHECK_THAT(with([&](json& j) { j["files"].erase(role); }),
               Contains(std::string("files.") + role) && Contains("missing"));
    CHECK_THAT(with([&](json& j) { j["files"][role] = nullptr; }), Contains(std::string("files.") + role));
    CHECK_THAT(with([&](json& j) { j["files"][role] = "../" + j["files"][role].get<std::string>(); }),
               Contains(std::string("files.") + role) && Contains("leaves the export folder"));
    CHECK_THAT(with([&](json& j) { j["files"][role] = "/tmp/x"; }),
               Contains(std::string("files.") + role) && Contains("absolute"));
    CHECK_THAT(with([&](json& j) { j["files"][role] = ""; }), Contains(std::string("files.") + role));
  }
  CHECK_THAT(with([](json& j) { j["files"]["graph"] = 3; }), Contains("files.graph"));
  CHECK_THAT(with([](json& j) { j["files"]["report"] = "a/../../r.html"; }), Contains("files.report"));
  CHECK_THAT(with([](json& j) { j["files"]["plugin"] = "lib.so"; }), Contains("files.plugin") && Contains("unknown"));
  CHECK_THAT(with([](json& j) { j["plugin_abi_version"] = nullptr; }), Contains("plugin_abi_version"));
  CHECK_THAT(with([](json& j) { j["plugin_abi_version"] = -1; }), Contains("plugin_abi_version"));
  CHECK_THAT(with([](json& j) { j["plugin_abi_version"] = 0; }), Contains("plugin_abi_version"));
  CHECK_THAT(with([](json& j) { j.erase("plugin_abi_version"); }),
             Contains("plugin_abi_version") && Contains("missing"));
  CHECK_THAT(with([](json& j) { j["target"] = "icvision"; }), Contains("plugin_abi_version") && Contains("icVision"));
  CHECK(with([](json& j) { j["target"] = "icvision", j["plugin_abi_version"] = nullptr; }).empty());
  // An RFModule export names its module, main and build files; no other export has them.
  const auto rfmodule = [](json& j) {
    j["target"] = "rfmodule";
    j["plugin_abi_version"] = nullptr;
    j["files"]["module"] = "BlueCupFilterModule.hpp";
    j["files"]["main"] = "main.cpp";
    j["files"]["cmake"] = "CMakeLists.txt";
  };
  CHECK(with(rfmodule).empty());
  CHECK(manifest_from_json([&] {
          json j = good;
          rfmodule(j);
          return j;
        }())
            .files.cmake == "CMakeLists.txt");
  CHECK_THAT(with([&](json& j) { rfmodule(j), j["files"].erase("main"); }), Contains("files.module"));
  CHECK_THAT(with([&](json& j) { rfmodule(j), j["files"]["cmake"] = "../CMakeLists.txt"; }),
             Contains("files.cmake") && Contains("leaves the export folder"));
  CHECK_THAT(with([&](json& j) { rfmodule(j), j["plugin_abi_version"] = 2; }),
             Contains("plugin_abi_version") && Contains("RFModule"));
  CHECK_THAT(with([](json& j) { j["files"]["module"] = "X.hpp"; }), Contains("files.module") && Contains("only"));
  CHECK_THAT(with([](json& j) { j["endpoint"] = "otsu"; }), Contains("endpoint") && Contains("object"));
  CHECK_THAT(with([](json& j) { j["endpoint"]["kind"] = "median"; }), Contains("endpoint.kind"));
  CHECK_THAT(with([](json& j) { j["endpoint"].erase("kind"); }), Contains("endpoint.kind") && Contains("missing"));
  CHECK_THAT(with([](json& j) { j["endpoint"]["block_radius"] = 0; }), Contains("block_radius"));
  CHECK_THAT(with([](json& j) { j["endpoint"]["block_radius"] = 2.5; }), Contains("endpoint.block_radius"));
  CHECK_THAT(with([](json& j) { j["endpoint"]["offset"] = 1e12; }), Contains("endpoint.offset"));
  CHECK_THAT(with([](json& j) { j["endpoint"]["offset"] = 65; }), Contains("offset"));
  CHECK_THAT(with([](json& j) { j["endpoint"]["mean"] = 1; }), Contains("endpoint.mean") && Contains("unknown"));
  CHECK_THAT(with([](json& j) { j["instances"] = "blobs"; }), Contains("instances") && Contains("blobs"));
  CHECK_THAT(with([](json& j) { j["instances"] = 1; }), Contains("instances"));
  CHECK_THAT(with([](json& j) { j["instances"] = "watershed"; }), Contains("files.instances") && Contains("missing"));
  CHECK_THAT(with([](json& j) { j["files"]["instances"] = "cgpip_instances.hpp"; }),
             Contains("instances") && Contains("null"));
  CHECK_THAT(with([](json& j) { j["instances"] = "watershed", j["files"]["instances"] = "../cgpip_instances.hpp"; }),
             Contains("files.instances") && Contains("leaves the export folder"));
  CHECK_THAT(with([](json& j) {
               j["instances"] = "components", j["files"]["instances"] = "cgpip_instances.hpp", j["endpoint"] = nullptr;
             }),
             Contains("instances") && Contains("filter"));
  CHECK(with([](json& j) { j["instances"] = "watershed", j["files"]["instances"] = "cgpip_instances.hpp"; }).empty());
  CHECK_THAT(with([](json& j) { j.erase("scores"); }), Contains("scores") && Contains("missing"));
  CHECK_THAT(with([](json& j) { j["scores"]["before"] = 0.3; }), Contains("scores.before"));
  CHECK_THAT(with([](json& j) { j["scores"]["after"]["training"]["fitness"] = "low"; }),
             Contains("scores.after.training.fitness"));
  CHECK_THAT(with([](json& j) { j["scores"]["after"]["training"].erase("fitness"); }),
             Contains("scores.after.training.fitness") && Contains("missing"));
  CHECK_THAT(with([](json& j) { j["scores"]["before"]["validation"]["mcc"] = true; }),
             Contains("scores.before.validation.mcc"));
  CHECK_THAT(with([](json& j) { j["scores"]["before"]["training"]["f1"] = 1; }), Contains("f1") && Contains("unknown"));
  CHECK_THAT(with([](json& j) { j["extra"] = 1; }), Contains("extra") && Contains("unknown"));

  // Never the bad value unbounded: a long string and a deep array are named, not printed.
  const std::string long_text(1 << 20, 'x');
  CHECK(with([&](json& j) { j["target"] = long_text; }).size() < 300);
  CHECK(with([&](json& j) { j["files"]["source"] = long_text; }).size() < 300);
  json deep = json::array();
  for (int i = 0; i < 50000; ++i) {
    json outer = json::array();
    outer.push_back(std::move(deep));
    deep = std::move(outer);
  }
  json j = good;
  j["class"] = std::move(deep);
  const std::string e = error_of(j);
  CHECK_THAT(e, Contains("class"));
  CHECK(e.size() < 300);
}

TEST_CASE("a manifest file is read with its name in every message, and bounded in size") {
  TempDir dir("manifest_file");
  CHECK_THROWS_WITH(load_manifest(dir.path()), Catch::Contains("export.json"));
  std::ofstream(dir.path() / "export.json") << "{\"format\": ";
  CHECK_THROWS_WITH(load_manifest(dir.path()), Catch::Contains("export.json") && Catch::Contains("not valid JSON"));
  std::ofstream(dir.path() / "export.json")
      << manifest_to_json(example()).dump() << std::string(kMaxExportManifestBytes, ' ');
  CHECK_THROWS_WITH(load_manifest(dir.path()), Catch::Contains("export.json") && Catch::Contains("bytes"));
  json j = manifest_to_json(example());
  j["files"]["detector"] = "../pruned.json";
  std::ofstream(dir.path() / "export.json", std::ios::trunc) << j.dump();
  CHECK_THROWS_WITH(load_manifest(dir.path()), Catch::Contains("export.json") && Catch::Contains("files.detector"));
}

TEST_CASE("export_file keeps every file inside the export folder") {
  TempDir dir("manifest_paths");
  TempDir outside("manifest_outside");
  std::ofstream(dir.path() / "a.hpp") << "";
  fs::create_directories(dir.path() / "sub");
  std::ofstream(dir.path() / "sub" / "b.hpp") << "";
  std::ofstream(outside.path() / "c.hpp") << "";
  CHECK(export_file(dir.path(), "a.hpp") == dir.path() / "a.hpp");
  CHECK(export_file(dir.path(), "sub/b.hpp") == dir.path() / "sub" / "b.hpp");
  CHECK(export_file(dir.path(), "missing.hpp") == dir.path() / "missing.hpp");  // the caller says it is missing
  CHECK_THROWS_AS(export_file(dir.path(), "../x"), ExportManifestError);
  CHECK_THROWS_AS(export_file(dir.path(), "/etc/hostname"), ExportManifestError);
  fs::create_symlink(outside.path() / "c.hpp", dir.path() / "link.hpp");
  CHECK_THROWS_WITH(export_file(dir.path(), "link.hpp"), Catch::Contains("outside the export folder"));
  fs::create_directory_symlink(outside.path(), dir.path() / "linkdir");
  CHECK_THROWS_AS(export_file(dir.path(), "linkdir/c.hpp"), ExportManifestError);
  fs::create_symlink(dir.path() / "a.hpp", dir.path() / "inner.hpp");  // a link that stays inside is fine
  CHECK(export_file(dir.path(), "inner.hpp") == dir.path() / "inner.hpp");
}
