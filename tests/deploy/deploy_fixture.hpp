#pragma once
// A real evolved detector, exported as `cgpip train` exports it (RUN/export) and deployed once per test process:
// compiling a plugin takes seconds, so every test shares this one (and the one tampered copy of it).

#include <algorithm>
#include <fstream>
#include <iostream>
#include <memory>
#include <regex>
#include <sstream>

#include <opencv2/core.hpp>

#include "cgpip/codegen/export_detector.hpp"
#include "cgpip/deploy/build_plugin.hpp"
#include "cgpip/deploy/plugin.hpp"
#include "cgpip/deploy/verify_plugin.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "codegen/test_frames.hpp"
#include "codegen/test_genomes.hpp"
#include "support/temp_dir.hpp"

namespace cgpip::test {

inline std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void spit(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
}

struct DeployFixture {
  TempDir dir{"deploy"};
  std::filesystem::path run = dir.path() / "run", export_dir = run / "export";
  Genome genome;      // as pruned and exported (pruned.json)
  Detector detector;  // pruned.json's, with the polarity the export chose
  deploy::ExportedFilter filter;
  deploy::BuildResult build;
  std::unique_ptr<deploy::Plugin> plugin;

  DeployFixture() {
    // Evolved on the first demo scenes, as `cgpip train` would, then exported with pruning against them.
    Dataset data;
    data.name = "blue cup";
    data.root = dir.path() / "scenes";
    data.kind = TargetKind::mask;
    data.train = demo_training(3, {160, 120});
    codegen::ExportRequest request;
    request.source = (run / "best.json").string();
    request.dataset = &data;
    request.graph = false;
    request.report = false;
    request.timing_seconds = 0;
    // A short run may find that one plane, thresholded, is best, which pruning cuts down to no operation at all:
    // take the first seed whose pruned program still runs a few image operations, so the plugin has real work.
    for (std::uint64_t seed = 1;; ++seed) {
      request.detector.genome = evolve(data.train, seed, 600);
      codegen::export_detector(request, export_dir);
      detector = load_detector(export_dir / "pruned.json").detector;
      genome = detector.genome;
      if (decode(genome).ops.size() >= 3 || seed == 20) break;
    }
    filter = deploy::find_export(export_dir);
    build = deploy::build_plugin(filter);
    std::cerr << "deploy test: compiled " << filter.class_name << " in " << build.seconds << " s\n";
    plugin = std::make_unique<deploy::Plugin>(deploy::Plugin::load(build.library));
  }
};

inline DeployFixture& deployed() {
  static const std::unique_ptr<DeployFixture> f = std::make_unique<DeployFixture>();
  return *f;
}

// A copy of the export whose threshold was moved in the generated header (to the median of the program's output
// on a demo scene, so that about half of the pixels flip), compiled: what a hand-edited or stale plugin looks like.
struct TamperedFixture {
  TempDir dir{"deploy_tampered"};
  std::filesystem::path export_dir = dir.path() / "export";
  double threshold = 0;
  deploy::BuildResult build;
  std::unique_ptr<deploy::Plugin> plugin;

  TamperedFixture() {
    const DeployFixture& good = deployed();
    std::filesystem::create_directories(export_dir);
    for (const auto& e : std::filesystem::directory_iterator(good.export_dir))
      if (e.is_regular_file()) std::filesystem::copy_file(e.path(), export_dir / e.path().filename());
    const Phenotype program = decode(good.genome);
    cv::Mat out =
        run_program(program, frame_to_planes(deploy::demo_sample_frames(1).front().frame)).reshape(1, 1).clone();
    std::vector<float> v(out.begin<float>(), out.end<float>());
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    threshold = v[v.size() / 2];
    const auto header = export_dir / (good.filter.class_name + ".hpp");
    const std::string text = slurp(header);
    const std::regex line(R"(static constexpr double kThreshold = [^;]*;)");
    std::ostringstream replacement;
    replacement.precision(17);
    replacement << "static constexpr double kThreshold = " << threshold << ";";
    const std::string edited = std::regex_replace(text, line, replacement.str());
    if (edited == text) throw std::runtime_error("no kThreshold in " + header.string());
    spit(header, edited);
    build = deploy::build_plugin(deploy::find_export(export_dir));
    std::cerr << "deploy test: compiled the tampered copy in " << build.seconds << " s\n";
    plugin = std::make_unique<deploy::Plugin>(deploy::Plugin::load(build.library));
  }
};

inline TamperedFixture& tampered() {
  static const std::unique_ptr<TamperedFixture> f = std::make_unique<TamperedFixture>();
  return *f;
}

}  // namespace cgpip::test
