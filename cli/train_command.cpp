#include <iostream>
#include <memory>
#include <optional>

#include "cgpip/genome/vote.hpp"
#include "cgpip/training/run_training.hpp"
#include "cgpip/training/training_report.hpp"
#include "cgpip/training/write_report.hpp"
#include "commands.hpp"
#include "http_options.hpp"
#include "job_options.hpp"
#include "stop_signal.hpp"

namespace cgpip {

namespace {

struct TrainArgs {
  DatasetArgs dataset;
  JobArgs job;
  std::string out = "runs/latest";
  TrainSettings settings;
  bool export_code = true;
  HttpArgs http;
  std::optional<int> vote;
};

// A vote of four searches generalised best on the training halves of the shared tasks (docs/generalisation.md,
// "A vote of independent runs"), so it is the default where it can run: detectors (masks) of the quality objective
// alone. The thesis' preset is one search, as the thesis ran it.
int vote_of(const TrainArgs& args, const TrainSettings& s, const Dataset& dataset) {
  if (args.vote) return *args.vote;
  const bool masks =
      s.fitness.value_or(dataset.kind == TargetKind::mask ? FitnessType::mcc : FitnessType::mae) == FitnessType::mcc;
  return args.job.preset == "thesis" || !masks || s.search.time_objective ? 1 : kDefaultVote;
}

void run(const TrainArgs& args) {
  const Dataset dataset = load_dataset_args(args.dataset);
  TrainSettings settings = args.settings;
  settings.fitness = fitness_of(args.job, dataset);
  settings.stop = args.job.stop;
  settings.graph_length = args.job.graph_length;
  settings.seed = args.job.seed;
  settings.search = search_of(args.job);
  settings.vote = vote_of(args, settings, dataset);
  std::cerr << "cgpip: " << settings.islands << (settings.islands == 1 ? " island, " : " islands, ");
  std::cerr << describe_limits(settings.stop);
  if (settings.vote > 1)
    std::cerr << ", shared by a vote of " << settings.vote << " searches (at least "
              << (settings.quorum > 0 ? settings.quorum : half_quorum(settings.vote)) << " must mark a pixel)";
  std::cerr << "\n";
  const auto log = [](const std::string& line) { std::cerr << "cgpip: " << line << "\n"; };
  if (auto web = dashboard_options(args.http, std::filesystem::path(args.out) / "dashboard-cache", log)) {
    settings.observe = [web = *web, log](Cluster& cluster) -> std::shared_ptr<void> {
      auto d = std::make_shared<dashboard::Dashboard>(cluster, web);
      log("dashboard on " + d->address());
      return d;
    };
  }
  TrainResult result = run_training(dataset, settings, stop_requested());
  write_report(args.out, training_report(dataset, settings, std::move(result)), {args.export_code, settings.progress});
  std::cout << "results: " << std::filesystem::absolute(args.out).string() << "\n";
}

}  // namespace

void add_train_command(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  TrainSettings& s = args->settings;
  auto* cmd = app.add_subcommand("train", "Evolve a detector (or filter) on a dataset folder and write its results");
  // A later option wins, so scripts can set defaults that a user's arguments override.
  cmd->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  add_dataset_options(*cmd, args->dataset);
  cmd->add_option("--out", args->out, "Folder for best.json, history.csv, summary.json, masks/ and overlays/")
      ->capture_default_str();
  cmd->add_option("--islands", s.islands, "Islands, one thread each (the thesis used 8)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  add_job_options(*cmd, args->job);
  cmd->add_option("--vote", args->vote,
                  "Train this many detectors, each by a search of its own with its share of the budget, and make a "
                  "pixel the object where at least half of them mark it (default: " +
                      std::to_string(kDefaultVote) +
                      " for masks, 1 with --preset thesis, --objectives quality,time "
                      "or a filter)")
      ->check(CLI::Range(1, kMaxVoters));
  cmd->add_option("--quorum", s.quorum, "With --vote: how many detectors must mark a pixel (0: at least half)")
      ->capture_default_str()
      ->check(CLI::Range(0, kMaxVoters));
  cmd->add_option("--cache-mb", s.cache_mb,
                  "Memory for cached node results, all islands together, at most 128 per island (0: no cache)")
      ->capture_default_str();
  add_off_flag(*cmd, "--no-early-rejection", s.early_rejection,
               "Evaluate every offspring on every image, even once it cannot beat its parent (the same run, slower)");
  add_off_flag(*cmd, "--no-progress", s.progress, "Do not print the progress line");
  add_off_flag(*cmd, "--no-export", args->export_code, "Do not prune and export the detector as C++ into OUT/export");
  add_http_options(*cmd, args->http);
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
