// `cgpip export` and the export at the end of `cgpip train`, through the real binary.

#include <catch2/catch.hpp>

#include <cstdio>
#include <regex>

#include <nlohmann/json.hpp>

#include "cgpip/codegen/export_manifest.hpp"
#include "cgpip/codegen/prune.hpp"
#include "cgpip/datasets/dataset.hpp"
#include "cgpip/datasets/demo_scenes.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/island/evaluator.hpp"
#include "cgpip/island/score_interval.hpp"
#include "support/run_cgpip.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip;
using namespace cgpip::codegen;
using namespace cgpip::test;
namespace fs = std::filesystem;

namespace {

// The plugin ABI version as plugin_abi.h defines it, read from its text: codegen writes it into export.json.
unsigned plugin_abi_version_in_header() {
  const std::string text = read_file(fs::path(CGPIP_SOURCE_DIR) / "deploy/include/cgpip/deploy/plugin_abi.h");
  std::smatch m;
  REQUIRE(std::regex_search(text, m, std::regex(R"(#define CGPIP_PLUGIN_ABI_VERSION (\d+)u)")));
  return static_cast<unsigned>(std::stoul(m[1]));
}

// Whether the program marks the object with inverted polarity on these images: its training MCC is negative.
bool negative_mcc(const Genome& g, const fs::path& scenes) {
  const Dataset d = load_dataset(scenes);
  Evaluator e(d.train, FitnessType::mcc, EvaluatorOptions{.cache = false});
  return e.evaluate(decode(g)).confusion.mcc() < 0;
}

double per_image_fitness(const Genome& g, const fs::path& scenes) {
  const Dataset d = load_dataset(scenes);
  Evaluator e(d.train, FitnessType::mcc, EvaluatorOptions{.cache = false, .aggregate = MccAggregate::per_image});
  return e.evaluate(decode(g)).fitness;
}

// Every src= and href= of a self-contained page is a data: URI (or an anchor).
std::vector<std::string> external_references(const std::string& html) {
  std::vector<std::string> refs;
  const std::regex ref(R"re((?:src|href)\s*=\s*"([^"]*)")re");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), ref); it != std::sregex_iterator(); ++it) {
    const std::string target = (*it)[1];
    if (target.rfind("data:", 0) != 0 && target.rfind("#", 0) != 0) refs.push_back(target);
  }
  return refs;
}

// A small trained run, shared by the sections of a test case (they re-enter it, the run stays).
struct Run {
  TempDir dir{"export_cli"};
  fs::path scenes = dir.path() / "scenes", run = dir.path() / "run";
  CommandResult train;
  Run() {
    DemoSceneOptions o;
    o.train = 3;
    o.validation = 2;
    o.size = {160, 120};
    write_demo_scenes(scenes, o);
    train = run_cgpip("train " + q(scenes) + " --islands 1 --max-evals 300 --seed 4 --vote 1 --no-progress --out " +
                      q(run));
  }
};

Run& trained() {
  static const std::unique_ptr<Run> r = std::make_unique<Run>();
  return *r;
}

}  // namespace

TEST_CASE("cgpip train exports its detector, and cgpip export writes code, pruned.json, graph.svg and report.html") {
  Run& r = trained();
  INFO(r.train.output);
  REQUIRE(r.train.status == 0);

  SECTION("the run's export/ folder") {
    for (const char* f :
         {"ScenesFilter.hpp", "ScenesFilter.cpp", "cgpip_ops.hpp", "pruned.json", "graph.svg", "report.html"})
      CHECK(fs::is_regular_file(r.run / "export" / f));
    const auto summary = nlohmann::json::parse(read_file(r.run / "summary.json"));
    CHECK(summary["export"]["class"] == "ScenesFilter");
    CHECK(summary["export"]["pruning"]["fitness_after"].get<double>() <=
          summary["export"]["pruning"]["fitness_before"].get<double>());
    const auto meta = load_genome_meta(r.run / "best.json");
    CHECK(meta["images"]["train"].size() == 3);
    CHECK(meta["images"]["validation"].size() == 2);
    CHECK(meta["dataset_root"] == fs::absolute(r.scenes).lexically_normal().generic_string());

    // best.json is a version-2 detector file; polarity and fitness type are its fields, not meta's.
    const auto best = nlohmann::json::parse(read_file(r.run / "best.json"));
    CHECK(best["version"] == 2);
    CHECK(best["detector"]["fitness_type"] == "mcc");
    CHECK(best["detector"]["inverted"] == summary["inverted"]);
    CHECK_FALSE(meta.contains("inverted"));
    CHECK_FALSE(meta.contains("fitness_type"));
    const Detector d = load_detector(r.run / "best.json").detector;
    CHECK(d.inverted == negative_mcc(d.genome, r.scenes));

    // export.json names every file by its role, and they are there.
    const codegen::ExportManifest m = codegen::load_manifest(r.run / "export");
    CHECK(m.class_name == "ScenesFilter");
    CHECK(m.target == ExportTarget::plain);
    CHECK(m.files.header == "ScenesFilter.hpp");
    CHECK(m.files.source == "ScenesFilter.cpp");
    CHECK(m.files.runtime == "cgpip_ops.hpp");
    CHECK(m.files.detector == "pruned.json");
    CHECK(m.files.graph == "graph.svg");
    CHECK(m.files.report == "report.html");
    CHECK(m.plugin_abi_version == plugin_abi_version_in_header());
    CHECK(m.endpoint == load_detector(r.run / "export" / "pruned.json").detector.genome.endpoint);
    // Instances only when asked for.
    CHECK_FALSE(m.instances);
    CHECK_FALSE(m.files.instances);
    CHECK_FALSE(fs::exists(r.run / "export" / "cgpip_instances.hpp"));
    // Its scores are the run's: before pruning best.json's training fitness, after it pruned.json's.
    REQUIRE(m.before);
    REQUIRE(m.after);
    CHECK(m.before->training.fitness == meta["training_fitness"].get<double>());
    CHECK(m.after->training.fitness ==
          load_genome_meta(r.run / "export" / "pruned.json")["training_fitness"].get<double>());
    CHECK(m.after->training.fitness <= m.before->training.fitness);
    // Pruning kept the fitness the search optimised, the default's per-image MCC, which best.json records.
    CHECK(meta["fitness_aggregate"] == "per-image");
    CHECK(summary["export"]["pruning"]["fitness"] == "per-image MCC");
    const Detector exported = load_detector(r.run / "export" / "pruned.json").detector;
    CHECK(summary["export"]["pruning"]["fitness_after"].get<double>() == per_image_fitness(exported.genome, r.scenes));
    CHECK(summary["export"]["pruning"]["fitness_before"].get<double>() ==
          per_image_fitness(load_detector(r.run / "best.json").detector.genome, r.scenes));
    REQUIRE(m.after->training.mcc);
    CHECK(1.0 - std::abs(*m.after->training.mcc) == Approx(m.after->training.fitness).margin(1e-12));
    CHECK(m.after->validation);
    // The pruned detector's polarity is its own, from the training images.
    const Detector pruned = load_detector(r.run / "export" / "pruned.json").detector;
    CHECK(pruned.inverted == negative_mcc(pruned.genome, r.scenes));
  }

  SECTION("cgpip export best.json --name BlueCup, pruning against the images recorded in best.json") {
    const fs::path out = r.dir.path() / "bluecup";
    const CommandResult e = run_cgpip("export " + q(r.run / "best.json") + " --name BlueCup --out " + q(out));
    INFO(e.output);
    REQUIRE(e.status == 0);
    CHECK_THAT(e.output, Catch::Contains("pruning: "));
    CHECK_THAT(e.output, Catch::Contains("active nodes"));
    const std::string cpp = read_file(out / "BlueCupFilter.cpp");
    CHECK_THAT(cpp, Catch::Contains("cv::Mat BlueCupFilter::output(const std::vector<cv::Mat>& planes)"));
    CHECK(read_file(out / "cgpip_ops.hpp") ==
          read_file(fs::path(CGPIP_SOURCE_DIR) / "functions/include/cgpip/functions/ops.hpp"));

    // pruned.json is a valid genome, not worse on the training images than best.json.
    const Genome pruned = load_genome(out / "pruned.json");
    const auto pruned_meta = load_genome_meta(out / "pruned.json");
    const auto best_meta = load_genome_meta(r.run / "best.json");
    CHECK(pruned_meta["training_fitness"].get<double>() <= best_meta["training_fitness"].get<double>());
    CHECK(pruned_meta["pruning"]["active_nodes_after"].get<int>() ==
          static_cast<int>(decode(pruned).active_nodes.size()));

    const std::string svg = read_file(out / "graph.svg");
    CHECK_THAT(svg, Catch::Contains("<svg"));
    CHECK_THAT(svg, Catch::Contains("data:image/png;base64,"));
    CHECK(external_references(svg).empty());
    for (const Operation& op : decode(pruned).ops)
      CHECK_THAT(svg, Catch::Contains("node" + std::to_string(op.genome_node)));

    const std::string html = read_file(out / "report.html");
    CHECK_THAT(html, Catch::Contains("<svg"));
    CHECK_THAT(html, Catch::Contains("Time per frame"));
    CHECK_THAT(html, Catch::Contains("BlueCupFilter::output"));
    CHECK_THAT(html, Catch::Contains("data:image/jpeg;base64,"));  // the overlays
    // The pruned detector's validation MCC with its interval over the images redrawn, recomputed here from each
    // validation image alone; and each overlay names its image's MCC.
    {
      const Dataset d = load_dataset(r.scenes);
      const Phenotype program = decode(pruned);
      const bool inverted = negative_mcc(pruned, r.scenes);
      std::vector<Confusion> per_image;
      for (const Sample& v : d.validation) {
        Evaluator one(std::span<const Sample>(&v, 1), FitnessType::mcc, EvaluatorOptions{.cache = false});
        per_image.push_back(held_out_scores_of(one.evaluate(program), FitnessType::mcc, inverted).confusion);
        char caption[160];
        std::snprintf(caption, sizeof caption, "%s · MCC %.4f", v.name.c_str(), per_image.back().mcc());
        CHECK_THAT(html, Catch::Contains(caption));
      }
      const ScoreInterval i = mcc_interval(per_image);
      char shown[160];
      std::snprintf(shown, sizeof shown, "(%.4f..%.4f over the %zu images redrawn)", i.low, i.high, i.images);
      CHECK_THAT(html, Catch::Contains(shown));
    }
    const auto refs = external_references(html);
    INFO("external references: " << (refs.empty() ? "" : refs.front()));
    CHECK(refs.empty());
  }

  SECTION("--instances watershed: the class also labels instances, with cgpip_instances.hpp beside it, and says so") {
    const fs::path out = r.dir.path() / "instances";
    const CommandResult e =
        run_cgpip("export " + q(r.run / "best.json") + " --name BlueCup --instances watershed --out " + q(out));
    INFO(e.output);
    REQUIRE(e.status == 0);
    CHECK_THAT(e.output, Catch::Contains("instances: BlueCupFilter also labels the objects of its mask (watershed"));
    CHECK_THAT(e.output, Catch::Contains("cgpip_instances.hpp"));
    CHECK(read_file(out / "cgpip_instances.hpp") ==
          read_file(fs::path(CGPIP_SOURCE_DIR) / "instances/include/cgpip/instances/instances_runtime.hpp"));
    CHECK_THAT(read_file(out / "BlueCupFilter.hpp"),
               Catch::Contains("static cv::Mat instances(const cv::Mat& frame);"));
    CHECK_THAT(read_file(out / "report.html"), Catch::Contains("Instances (watershed"));
    const codegen::ExportManifest m = codegen::load_manifest(out);
    CHECK(m.instances == cgpip::instances::InstanceMethod::watershed);
    CHECK(m.files.instances == "cgpip_instances.hpp");
    CHECK(m.plugin_abi_version == plugin_abi_version_in_header());

    const CommandResult bad =
        run_cgpip("export " + q(r.run / "best.json") + " --instances blobs --out " + q(r.dir.path() / "blobs"));
    CHECK(bad.status != 0);
    CHECK_THAT(bad.output, Catch::Contains("--instances") && Catch::Contains("blobs"));
    CHECK_FALSE(fs::exists(r.dir.path() / "blobs"));
  }

  SECTION("--target icvision writes an EvolvedFilterModule") {
    const fs::path out = r.dir.path() / "icv";
    const CommandResult e =
        run_cgpip("export " + q(r.run / "best.json") + " --name BlueCup --target icvision --out " + q(out));
    INFO(e.output);
    REQUIRE(e.status == 0);
    CHECK_THAT(read_file(out / "BlueCupFilter.h"), Catch::Contains("class BlueCupFilter : public EvolvedFilterModule"));
    const codegen::ExportManifest m = codegen::load_manifest(out);
    CHECK(m.target == ExportTarget::icvision);
    CHECK(m.files.header == "BlueCupFilter.h");
    CHECK_FALSE(m.plugin_abi_version);
  }

  SECTION("--target rfmodule writes a YARP RFModule with its build, named in the manifest") {
    const fs::path out = r.dir.path() / "rfm";
    const CommandResult e =
        run_cgpip("export " + q(r.run / "best.json") + " --name BlueCup --target rfmodule --out " + q(out));
    INFO(e.output);
    REQUIRE(e.status == 0);
    const codegen::ExportManifest m = codegen::load_manifest(out);
    CHECK(m.target == ExportTarget::rfmodule);
    CHECK(m.files.header == "BlueCupFilter.hpp");
    REQUIRE(m.files.module);
    CHECK_THAT(read_file(out / *m.files.module),
               Catch::Contains("class BlueCupFilterModule : public yarp::os::RFModule"));
    CHECK_THAT(read_file(out / *m.files.cmake),
               Catch::Contains("add_executable(blue-cup-filter main.cpp BlueCupFilter.cpp)"));
    CHECK(fs::is_regular_file(out / *m.files.main));
    CHECK_FALSE(m.plugin_abi_version);
  }

  SECTION("without a dataset it says it does not prune, and still writes the code and the graph") {
    const fs::path out = r.dir.path() / "nodata";
    const CommandResult e = run_cgpip("export " + q(r.run / "best.json") + " --no-dataset --out " + q(out));
    INFO(e.output);
    REQUIRE(e.status == 0);
    CHECK_THAT(e.output, Catch::Contains("not pruned"));
    CHECK_THAT(e.output, Catch::Contains("No dataset"));
    CHECK(fs::is_regular_file(out / "ScenesFilter.cpp"));
    CHECK(fs::is_regular_file(out / "graph.svg"));
    CHECK(load_detector(out / "pruned.json").detector == load_detector(r.run / "best.json").detector);
    const codegen::ExportManifest m = codegen::load_manifest(out);
    CHECK_FALSE(m.before);
    CHECK_FALSE(m.after);
    CHECK(m.files.report);
  }

  SECTION("a dataset that has moved is named, with what to do") {
    const fs::path moved = r.dir.path() / "moved.json";
    auto j = nlohmann::json::parse(read_file(r.run / "best.json"));
    j["meta"]["dataset_root"] = (r.dir.path() / "gone").string();
    std::ofstream(moved) << j.dump(2);
    const CommandResult e = run_cgpip("export " + q(moved) + " --out " + q(r.dir.path() / "x"));
    CHECK(e.status != 0);
    CHECK_THAT(e.output, Catch::Contains("gone"));
    CHECK_THAT(e.output, Catch::Contains("--dataset"));
    const CommandResult ok =
        run_cgpip("export " + q(moved) + " --dataset " + q(r.scenes) + " --out " + q(r.dir.path() / "x"));
    INFO(ok.output);
    CHECK(ok.status == 0);
    CHECK_THAT(ok.output, Catch::Contains("pruning: "));
  }
}

TEST_CASE("cgpip export takes a version-1 best.json of an earlier build, with the polarity its meta records") {
  TempDir dir("export_v1");
  const fs::path v1 = fs::path(CGPIP_SOURCE_DIR) / "tests/genome/data/best_v1.json";
  for (const bool inverted : {false, true}) {
    auto j = nlohmann::json::parse(read_file(v1));
    REQUIRE(j["version"] == 1);
    j["meta"]["inverted"] = inverted;
    const fs::path file = dir.path() / "best.json", out = dir.path() / ("out" + std::to_string(inverted));
    std::ofstream(file, std::ios::trunc) << j.dump(2);
    const CommandResult e = run_cgpip("export " + q(file) + " --no-dataset --no-report --out " + q(out));
    INFO(e.output);
    REQUIRE(e.status == 0);
    const auto pruned = nlohmann::json::parse(read_file(out / "pruned.json"));
    CHECK(pruned["version"] == 2);
    CHECK(pruned["detector"]["inverted"] == inverted);
    CHECK(pruned["detector"]["fitness_type"] == "mcc");
    CHECK(load_genome(out / "pruned.json") == load_genome(v1));
    CHECK_THAT(read_file(out / (codegen::load_manifest(out).files.header)),
               Catch::Contains(inverted ? "kInverse = true" : "kInverse = false"));
  }
}

TEST_CASE("cgpip export refuses a corrupt genome with a message naming the field") {
  TempDir dir("export_bad");
  const fs::path file = dir.path() / "best.json";
  auto write_with = [&](const std::function<void(nlohmann::json&)>& corrupt) {
    Genome g;
    g.nodes.resize(3);
    nlohmann::json j = genome_to_json(g);
    corrupt(j);
    std::ofstream(file) << j.dump();
  };
  SECTION("an unknown function") {
    write_with([](nlohmann::json& j) { j["nodes"][2]["function"] = "blur9"; });
    const CommandResult e = run_cgpip("export " + q(file) + " --out " + q(dir.path() / "o"));
    CHECK(e.status != 0);
    CHECK_THAT(e.output, Catch::Contains("nodes[2].function"));
    CHECK_THAT(e.output, Catch::Contains("blur9"));
  }
  SECTION("a connection out of range") {
    write_with([](nlohmann::json& j) { j["nodes"][1]["connections"][0] = 9; });
    const CommandResult e = run_cgpip("export " + q(file) + " --out " + q(dir.path() / "o"));
    CHECK(e.status != 0);
    CHECK_THAT(e.output, Catch::Contains("nodes[1].connections[0]"));
  }
  SECTION("a missing threshold") {
    write_with([](nlohmann::json& j) { j.erase("threshold"); });
    const CommandResult e = run_cgpip("export " + q(file) + " --out " + q(dir.path() / "o"));
    CHECK(e.status != 0);
    CHECK_THAT(e.output, Catch::Contains("threshold"));
    CHECK_THAT(e.output, Catch::Contains("missing"));
  }
  SECTION("not JSON at all") {
    std::ofstream(file) << "{\"format\": \"cgpip-genome\", ";
    const CommandResult e = run_cgpip("export " + q(file) + " --out " + q(dir.path() / "o"));
    CHECK(e.status != 0);
    CHECK_THAT(e.output, Catch::Contains("not valid JSON"));
  }
  CHECK_FALSE(fs::exists(dir.path() / "o"));
}
