#include <cstdio>
#include <iostream>
#include <optional>

#include "cgpip/codegen/detector_front.hpp"
#include "cgpip/codegen/export_detector.hpp"
#include "cgpip/codegen/training_images.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/instances/label_instances.hpp"
#include "commands.hpp"

namespace cgpip {

namespace {

struct ExportArgs {
  std::string genome;
  std::string name;
  std::string out = "export";
  std::string dataset;
  std::string target = "plain";
  std::string instances;  // empty: the filter makes the mask only
  bool no_dataset = false;
  bool no_prune = false;
  bool no_graph = false;
  bool no_report = false;
  std::optional<double> max_ms;
  std::string front;  // empty: front.json beside GENOME
};

std::string ms_text(double ms) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f ms", ms);
  return b;
}

void run(const ExportArgs& args) {
  VoteFile file = load_vote(args.genome);
  Detector& detector = file.vote.members.front();
  const bool voting = !file.vote.single();
  std::optional<instances::InstanceMethod> method;
  if (!args.instances.empty()) {
    method = instances::parse_instance_method(args.instances);
    if (!method) throw UsageError("--instances must be components or watershed, got '" + args.instances + "'");
    if (!file.vote.binary()) throw UsageError("--instances needs a detector that makes masks (mcc), not a filter");
  }
  if (voting && args.max_ms)
    throw UsageError("--max-ms picks from the front of one search; " + args.genome + " is a vote of " +
                     std::to_string(file.vote.members.size()) + " detectors, which has none");
  if (voting && args.target == "icvision")
    throw UsageError("--target icvision: an icVision filter is one evolved program; " + args.genome + " is a vote of " +
                     std::to_string(file.vote.members.size()) + " (export it as plain or rfmodule)");
  nlohmann::json& meta = file.meta;
  std::string front_svg, front_note;
  if (args.max_ms) {
    // The choice reads the training fitness and the time measured after the run, never the validation scores.
    const std::filesystem::path path = args.front.empty()
                                           ? std::filesystem::path(args.genome).parent_path() / "front.json"
                                           : std::filesystem::path(args.front);
    if (!std::filesystem::exists(path))
      throw UsageError("--max-ms: no " + path.string() + " (a front is written by `cgpip train --objectives " +
                       "quality,time`; give --front FILE for another)");
    const std::vector<codegen::FrontEntry> front = codegen::load_front(path);
    const std::optional<std::size_t> pick = codegen::pick_by_time(front, *args.max_ms);
    if (!pick) {
      double fastest = front.empty() ? 0 : front.front().measured_ms;
      for (const auto& e : front) fastest = std::min(fastest, e.measured_ms);
      throw UsageError("--max-ms " + ms_text(*args.max_ms) + ": no detector of " + path.string() + " runs within it" +
                       (front.empty() ? " (the front is empty)" : "; the fastest measured " + ms_text(fastest)));
    }
    const codegen::FrontEntry& e = front[*pick];
    detector = e.detector;
    meta["training_fitness"] = e.training_fitness;
    std::cerr << "cgpip: --max-ms " << ms_text(*args.max_ms) << ": point " << *pick + 1 << " of " << front.size()
              << " in " << path.string() << ", " << e.operations << " operations, measured " << ms_text(e.measured_ms)
              << " a frame at " << e.size.width << "x" << e.size.height << ", training fitness " << e.training_fitness
              << "\n";
    front_svg = codegen::front_svg(front, pick);
    front_note = "The ringed point is this detector: the best training fitness of the " + std::to_string(front.size()) +
                 " programs of " + path.string() + " measured within " + ms_text(*args.max_ms) +
                 " a frame (measured by `cgpip train` after the run, on its machine).";
  }
  std::optional<Dataset> dataset;
  if (!args.no_dataset) {
    std::optional<std::filesystem::path> root;
    if (!args.dataset.empty()) root = args.dataset;
    try {
      dataset = codegen::load_training_images(meta, root);
    } catch (const DatasetError& e) {
      throw UsageError(std::string(e.what()) +
                       (root ? ""
                             : "\n(the dataset recorded in " + args.genome +
                                   "; give --dataset DIR, or --no-dataset to export without pruning)"));
    }
    if (dataset)
      for (const std::string& w : dataset->warnings) std::cerr << "cgpip: warning: " << w << "\n";
  }
  const auto fill = [&](codegen::ExportOptions& request) {
    request.meta = meta;
    request.source = args.genome;
    request.name = args.name;
    request.target = args.target == "icvision"   ? codegen::ExportTarget::icvision
                     : args.target == "rfmodule" ? codegen::ExportTarget::rfmodule
                                                 : codegen::ExportTarget::plain;
    request.instances = method;
    request.prune = !args.no_prune;
    request.graph = !args.no_graph;
    request.report = !args.no_report;
    request.dataset = dataset ? &*dataset : nullptr;
    request.front_svg = front_svg;
    request.front_note = front_note;
  };
  if (dataset)
    std::cerr << "cgpip: pruning against " << dataset->train.size() << " training images of " << dataset->name << "\n";
  if (voting) {
    codegen::VoteExportRequest request;
    fill(request);
    request.vote = file.vote;
    std::cout << codegen::describe(codegen::export_vote(request, args.out), args.out);
  } else {
    codegen::ExportRequest request;
    fill(request);
    request.detector = detector;
    std::cout << codegen::describe(codegen::export_detector(request, args.out), args.out);
  }
  std::cout << "results: " << std::filesystem::absolute(args.out).string() << "\n";
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  auto* cmd = app.add_subcommand(
      "export",
      "Prune an evolved detector and write it as readable C++ (plus pruned.json, graph.svg, report.html, export.json)");
  cmd->add_option("GENOME", args->genome, "best.json of a training run (a detector, or a vote of detectors)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--name", args->name, "Class name prefix: NAME gives NAMEFilter (default: the dataset's name)");
  cmd->add_option("--out", args->out, "Output folder")->capture_default_str();
  cmd->add_option("--dataset", args->dataset,
                  "Dataset folder to prune against (default: the one recorded in the genome's meta)")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--no-dataset", args->no_dataset, "Use no images: no pruning, scores, thumbnails or overlays");
  cmd->add_option("--target", args->target,
                  "plain: an OpenCV class; icvision: an icVision EvolvedFilterModule; rfmodule: a YARP RFModule "
                  "(ImageOf<PixelRgb> in, the mask out) with its CMakeLists.txt, built against an installed YARP")
      ->capture_default_str()
      ->check(CLI::IsMember({"plain", "icvision", "rfmodule"}));
  cmd->add_option("--instances", args->instances,
                  "Also give the class instances(frame) and instancesFromPlanes(planes), which label the objects of "
                  "its mask as `cgpip apply --instances` does (writes cgpip_instances.hpp beside it): components, or "
                  "watershed (splits touching objects, e.g. cells). Default: the mask only")
      ->check(CLI::IsMember({"components", "watershed"}));
  cmd->add_flag("--no-prune", args->no_prune, "Export the program as evolved");
  cmd->add_flag("--no-graph", args->no_graph, "Do not draw graph.svg");
  cmd->add_flag("--no-report", args->no_report, "Do not write report.html");
  cmd->add_option("--max-ms", args->max_ms,
                  "Export, instead of the best, the fittest program of the run's front (train --objectives "
                  "quality,time) whose measured time per frame is within this many milliseconds")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--front", args->front, "The front to pick from with --max-ms (default: front.json beside GENOME)")
      ->check(CLI::ExistingFile);
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
