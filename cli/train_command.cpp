#include <iostream>
#include <regex>
#include <thread>

#include "cgpip/datasets/dataset.hpp"
#include "commands.hpp"
#include "training_run.hpp"

namespace cgpip {

namespace {

struct TrainArgs {
  std::string dataset;
  std::string out = "runs/latest";
  std::string fitness;
  std::string resize;
  std::string prefix;
  std::size_t train_count = 0;
  std::optional<std::size_t> validation_count;
  TrainSettings settings;
};

std::size_t count_images(const std::filesystem::path& dir) {
  static const std::regex image(R"(.*\.(png|jpe?g|bmp|tiff?)$)", std::regex::icase);
  std::size_t n = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file() && std::regex_match(e.path().filename().string(), image)) ++n;
  return n;
}

std::optional<cv::Size> parse_size(const std::string& text) {
  if (text.empty()) return std::nullopt;
  std::smatch m;
  if (!std::regex_match(text, m, std::regex(R"((\d+)[xX](\d+))")))
    throw UsageError("--resize expects WIDTHxHEIGHT, e.g. 320x240, got '" + text + "'");
  return cv::Size(std::stoi(m[1]), std::stoi(m[2]));
}

void run(const TrainArgs& args) {
  TrainSettings settings = args.settings;
  if (!args.fitness.empty()) {
    settings.fitness = parse_fitness_type(args.fitness);
    if (!settings.fitness) throw UsageError("--fitness must be mcc or mae, got '" + args.fitness + "'");
  }
  LoadOptions load;
  load.resize = parse_size(args.resize);
  load.name_prefix = args.prefix;
  load.train_count = args.train_count;
  const std::filesystem::path root(args.dataset);
  if (args.validation_count) {
    load.validation_count = *args.validation_count;
  } else if (!std::filesystem::is_directory(root / "validation")) {
    // Keep a validation set apart by default: half of the images, when there is no validation/ folder.
    load.validation_count = count_images(root / "images") / 2;
  }
  const Dataset dataset = load_dataset(root, load);
  for (const std::string& w : dataset.warnings) std::cerr << "cgpip: warning: " << w << "\n";
  std::cerr << "cgpip: " << dataset.name << ": " << dataset.train.size() << " training and " << dataset.validation.size()
            << " validation images, " << dataset.plane_count() << " planes; " << settings.islands << " islands, budget "
            << settings.stop.max_evaluations << " evaluations\n";
  const TrainResult result = run_training(dataset, settings);
  write_training_outputs(args.out, dataset, settings, result);
  std::cout << "results: " << std::filesystem::absolute(args.out).string() << "\n";
}

}  // namespace

void add_train_command(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  TrainSettings& s = args->settings;
  auto* cmd = app.add_subcommand("train", "Evolve a detector (or filter) on a dataset folder and write its results");
  // A later option wins, so scripts can set defaults that a user's arguments override.
  cmd->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  cmd->add_option("DATASET", args->dataset, "Folder with images/ and masks/ (or targets/), optionally validation/")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", args->out, "Folder for best.json, history.csv, summary.json, masks/ and overlays/")
      ->capture_default_str();
  cmd->add_option("--islands", s.islands, "Islands, one thread each (the thesis used 8)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd->add_option("--max-evals", s.stop.max_evaluations, "Stop after this many evaluations, all islands together (0: no limit)")
      ->capture_default_str();
  cmd->add_option("--target", s.stop.target_fitness, "Stop at this training fitness or better (0 is perfect)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e9));
  cmd->add_option("--time-limit", s.stop.time_limit_seconds, "Stop after this many seconds (0: no limit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--fitness", args->fitness, "mcc (Type B, masks) or mae (Type A, target images); default from the dataset")
      ->check(CLI::IsMember({"mcc", "mae"}));
  cmd->add_option("--graph-length", s.graph_length, "Nodes in the genome")->capture_default_str()->check(CLI::Range(1, 10000));
  cmd->add_option("--seed", s.seed, "Random seed; the same seed on one island gives the same run")->capture_default_str();
  cmd->add_option("--cache-mb", s.cache_mb, "Memory for cached node results, all islands together (0: no cache)")
      ->capture_default_str();
  cmd->add_option("--resize", args->resize, "Resize every image to WIDTHxHEIGHT before training");
  cmd->add_option("--prefix", args->prefix, "Use only images whose name starts with this");
  cmd->add_option("--train-count", args->train_count, "Training images to use (0: all)")->capture_default_str();
  cmd->add_option("--validation-count", args->validation_count,
                  "Without a validation/ folder, hold out this many images for validation (default: half)");
  cmd->add_flag("!--no-progress", s.progress, "Do not print the progress line");
  cmd->add_flag("!--no-export", s.export_code, "Do not prune and export the detector as C++ into OUT/export");
  cmd->callback([args] { run(*args); });
}

}  // namespace cgpip
