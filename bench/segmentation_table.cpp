// The engine's acceptance table: on each real dataset, a fixed split of 10 training and 10 validation
// images, CGP-IP with a budget of evaluations against the best single plane with the best global
// threshold (both chosen on the training images). Prints a Markdown table.

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cgpip/datasets/planes.hpp"
#include "cgpip/island/plane_threshold_baseline.hpp"
#include "training_run.hpp"

using namespace cgpip;

namespace {

struct Task {
  std::string label, folder, prefix;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Validation MCC of CGP-IP against the best plane-and-threshold baseline on the shared datasets"};
  std::string shared = std::string(CGPIP_SHARED_DIR) + "/datasets";
  TrainSettings s;
  s.stop.max_evaluations = 20000;
  s.islands = 2;
  s.progress = false;
  std::string resize = "320x240";
  std::vector<std::string> only;
  app.add_option("--datasets", shared, "Folder holding the shared datasets")->capture_default_str();
  app.add_option("--max-evals", s.stop.max_evaluations, "Evaluation budget per task")->capture_default_str();
  app.add_option("--islands", s.islands, "Islands")->capture_default_str();
  app.add_option("--seed", s.seed, "Seed")->capture_default_str();
  app.add_option("--only", only, "Run only these task labels");
  CLI11_PARSE(app, argc, argv);

  const std::vector<Task> tasks = {{"weizmann_horse", "weizmann_horse", ""},
                                   {"dsb2018 stained", "dsb2018_nuclei", "stain_"},
                                   {"dsb2018 fluorescence", "dsb2018_nuclei", "fluo_"},
                                   {"magnetic_tile", "magnetic_tile", ""}};
  std::printf("| task | train/val images | baseline plane | baseline val MCC | CGP-IP val MCC | CGP-IP train MCC | evaluations | seconds |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const Task& t : tasks) {
    if (!only.empty() && std::find(only.begin(), only.end(), t.label) == only.end()) continue;
    LoadOptions load;
    load.resize = cv::Size(320, 240);
    load.name_prefix = t.prefix;
    load.train_count = 10;
    load.validation_count = 10;
    const Dataset d = load_dataset(shared + "/" + t.folder, load);
    const PlaneThreshold base = fit_plane_threshold(d.train);
    const double base_val = score_plane_threshold(base, d.validation).mcc();
    const TrainResult r = run_training(d, s);
    std::printf("| %s | %zu/%zu | %s %s %d | %.3f | **%.3f** | %.3f | %llu | %.0f |\n", t.label.c_str(), d.train.size(),
                d.validation.size(), std::string(colour_plane_names()[static_cast<std::size_t>(base.plane)]).c_str(),
                base.inverted ? "<=" : ">", base.threshold, base_val, r.best.validation.mcc(), r.best.training.mcc(),
                static_cast<unsigned long long>(r.best.evaluations), r.best.seconds);
    std::fflush(stdout);
  }
  std::printf("\nsettings: %d islands, graph length 50, MCC fitness, seed %llu, budget %llu evaluations, images at 320x240\n",
              s.islands, static_cast<unsigned long long>(s.seed), static_cast<unsigned long long>(s.stop.max_evaluations));
  return 0;
}
