#include <iostream>

#include "cgpip/codegen/export_detector.hpp"
#include "cgpip/codegen/training_images.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "commands.hpp"

namespace cgpip {

namespace {

struct ExportArgs {
  std::string genome;
  std::string name;
  std::string out = "export";
  std::string dataset;
  std::string target = "plain";
  bool no_dataset = false;
  bool no_prune = false;
  bool no_graph = false;
  bool no_report = false;
};

void run(const ExportArgs& args) {
  const DetectorFile file = load_detector(args.genome);
  const nlohmann::json& meta = file.meta;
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
  codegen::ExportRequest request;
  request.detector = file.detector;
  request.meta = meta;
  request.source = args.genome;
  request.name = args.name;
  request.target = args.target == "icvision" ? codegen::ExportTarget::icvision : codegen::ExportTarget::plain;
  request.prune = !args.no_prune;
  request.graph = !args.no_graph;
  request.report = !args.no_report;
  request.dataset = dataset ? &*dataset : nullptr;
  if (dataset)
    std::cerr << "cgpip: pruning against " << dataset->train.size() << " training images of " << dataset->name << "\n";
  const codegen::ExportSummary summary = codegen::export_detector(request, args.out);
  std::cout << codegen::describe(summary, args.out);
  std::cout << "results: " << std::filesystem::absolute(args.out).string() << "\n";
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  auto* cmd = app.add_subcommand(
      "export",
      "Prune an evolved detector and write it as readable C++ (plus pruned.json, graph.svg, report.html, export.json)");
  cmd->add_option("GENOME", args->genome, "best.json of a training run")->required()->check(CLI::ExistingFile);
  cmd->add_option("--name", args->name, "Class name prefix: NAME gives NAMEFilter (default: the dataset's name)");
  cmd->add_option("--out", args->out, "Output folder")->capture_default_str();
  cmd->add_option("--dataset", args->dataset,
                  "Dataset folder to prune against (default: the one recorded in the genome's meta)")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--no-dataset", args->no_dataset, "Use no images: no pruning, scores, thumbnails or overlays");
  cmd->add_option("--target", args->target, "plain: an OpenCV class; icvision: an icVision EvolvedFilterModule")
      ->capture_default_str()
      ->check(CLI::IsMember({"plain", "icvision"}));
  cmd->add_flag("--no-prune", args->no_prune, "Export the program as evolved");
  cmd->add_flag("--no-graph", args->no_graph, "Do not draw graph.svg");
  cmd->add_flag("--no-report", args->no_report, "Do not write report.html");
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
