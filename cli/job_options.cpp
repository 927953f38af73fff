#include "job_options.hpp"

#include <filesystem>
#include <iostream>

#include "cgpip/datasets/image_size.hpp"
#include "commands.hpp"

namespace cgpip {

namespace {

std::optional<cv::Size> parse_resize(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const std::optional<cv::Size> size = parse_image_size(text);
  if (!size) throw UsageError("--resize expects WIDTHxHEIGHT, e.g. 320x240, got '" + text + "'");
  return size;
}

}  // namespace

void add_dataset_options(CLI::App& cmd, DatasetArgs& a) {
  cmd.add_option("DATASET", a.folder, "Folder with images/ and masks/ (or targets/), optionally validation/")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd.add_option("--resize", a.resize, "Resize every image to WIDTHxHEIGHT before training");
  cmd.add_option("--prefix", a.prefix, "Use only images whose name starts with this");
  cmd.add_option("--train-count", a.train_count, "Training images to use (0: all)")->capture_default_str();
  cmd.add_option("--validation-count", a.validation_count,
                 "Without a validation/ folder, hold out this many images for validation (default: half)");
}

void add_job_options(CLI::App& cmd, JobArgs& a) {
  cmd.add_option("--max-evals", a.stop.max_evaluations,
                 "Stop after this many evaluations, all islands together (0: no limit)")
      ->capture_default_str();
  cmd.add_option("--target", a.stop.target_fitness, "Stop at this training fitness or better (0 is perfect)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e9));
  cmd.add_option("--time-limit", a.stop.time_limit_seconds, "Stop after this many seconds (0: no limit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--fitness", a.fitness, "mcc (Type B, masks) or mae (Type A, target images); default from the dataset")
      ->check(CLI::IsMember({"mcc", "mae"}));
  cmd.add_option("--graph-length", a.graph_length, "Nodes in the genome")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  cmd.add_option("--seed", a.seed, "Random seed; the same seed on one island gives the same run")
      ->capture_default_str();
  cmd.add_option("--preset", a.preset,
                 "The search: 'default' (the thesis' with the evolved endpoints, parsimony and per-image fitness; see "
                 "docs/generalisation.md), 'thesis' (the "
                 "thesis' algorithm, draw for draw) or 'all' (every lever: endpoints, parsimony, photometric copies, "
                 "selection on held-out training images, per-image fitness)")
      ->capture_default_str()
      ->check(CLI::IsMember({"default", "thesis", "all"}));
  cmd.add_option("--endpoints", a.endpoints,
                 "Endpoints the evolution may choose, over the preset: a list of genome-threshold (or global), otsu "
                 "and adaptive");
  cmd.add_option("--parsimony", a.parsimony, "on or off, over the preset: the smaller of equally fit programs wins")
      ->check(CLI::IsMember({"on", "off"}));
  cmd.add_option("--parsimony-price", a.parsimony_price,
                 "With parsimony, the training fitness (1 - MCC, or MAE) each added operation must buy, over the "
                 "preset (0..0.1; 0: size only breaks ties)")
      ->check(CLI::Range(0.0, SearchSettings::kMaxParsimonyPrice));
  cmd.add_option("--augment", a.augment, "Photometric copies of each training image, over the preset (0..4)")
      ->check(CLI::Range(0, SearchSettings::kMaxAugment));
  cmd.add_option("--mirror", a.mirror,
                 "Mirror copies of each training image with its mask, over the preset (0..3): 1 left-right, 2 also "
                 "upside down, 3 also both (a half turn)")
      ->check(CLI::Range(0, SearchSettings::kMaxMirror));
  cmd.add_option("--select-share", a.selection_share,
                 "Share of the training images held out to choose the returned detector, over the preset (0..0.5)")
      ->check(CLI::Range(0.0, SearchSettings::kMaxSelectionShare));
  cmd.add_option("--per-image", a.per_image,
                 "on or off, over the preset: a mask's fitness is the mean of each training image's MCC, so every "
                 "image counts alike, instead of one MCC over all pixels")
      ->check(CLI::IsMember({"on", "off"}));
  cmd.add_flag("--ap50-fitness", a.ap50,
               "The fitness is 1 - mean AP at IoU 0.5 of the mask's connected components against the images' "
               "instance labels (labels16/ beside masks/), for counting objects; `cgpip train` only")
      ->excludes("--per-image");
  cmd.add_option("--restart-after", a.restart_after,
                 "Generations without improvement after which an island starts again from a random genome, over "
                 "the preset (0: never); the job keeps the best it gave up")
      ->check(CLI::Range(std::uint64_t{0}, SearchSettings::kMaxRestartAfter));
  cmd.add_option("--objectives", a.objectives,
                 "quality, or quality,time: also keep the front of programs that no other beats in both fitness and "
                 "estimated time per frame (front.json, front.svg, report.html; `cgpip export --max-ms` picks one)")
      ->capture_default_str()
      // Not CLI::IsMember, whose help and error would list the two choices as "{quality,quality,time}";
      // search_of() refuses any other value by name.
      ->type_name("quality|quality,time");
}

SearchSettings search_of(const JobArgs& a) {
  const std::optional<SearchSettings> preset = search_preset(a.preset);
  if (!preset) throw UsageError("--preset must be default, thesis or all, got '" + a.preset + "'");
  SearchSettings s = *preset;
  if (a.endpoints) {
    const auto kinds = EndpointKinds::parse(*a.endpoints);
    if (!kinds)
      throw UsageError("--endpoints expects a list of genome-threshold, otsu and adaptive, got '" + *a.endpoints + "'");
    s.endpoints = *kinds;
  }
  if (a.parsimony) s.parsimony = *a.parsimony == "on";
  if (a.parsimony_price) s.parsimony_price = *a.parsimony_price;
  if (s.parsimony_price > 0 && !s.parsimony)
    throw UsageError("--parsimony-price prices operations under parsimony, which is off: add --parsimony on");
  if (a.augment) s.augment = *a.augment;
  if (a.mirror) s.mirror = *a.mirror;
  if (a.selection_share) s.selection_share = *a.selection_share;
  if (a.restart_after) s.restart_after = *a.restart_after;
  if (a.per_image) s.aggregate = *a.per_image == "on" ? MccAggregate::per_image : MccAggregate::pooled;
  if (a.ap50) s.aggregate = MccAggregate::ap50;
  if (a.objectives != "quality" && a.objectives != "quality,time")
    throw UsageError("--objectives must be quality or quality,time, got '" + a.objectives + "'");
  s.time_objective = a.objectives == "quality,time";
  return s;
}

Dataset load_dataset_args(const DatasetArgs& a) {
  LoadOptions load;
  load.resize = parse_resize(a.resize);
  load.name_prefix = a.prefix;
  load.train_count = a.train_count;
  const std::filesystem::path root(a.folder);
  // Keep a validation set apart by default: half of the images --prefix takes, when there is no validation/ folder.
  if (a.validation_count)
    load.validation_count = *a.validation_count;
  else
    load.validation_half = true;
  Dataset dataset = load_dataset(root, load);
  for (const std::string& w : dataset.warnings) std::cerr << "cgpip: warning: " << w << "\n";
  std::cerr << "cgpip: " << dataset.name << ": " << dataset.train.size() << " training and "
            << dataset.validation.size() << " validation images, " << dataset.plane_count() << " planes\n";
  return dataset;
}

FitnessType fitness_of(const JobArgs& a, const Dataset& dataset) {
  if (a.fitness.empty()) return dataset.kind == TargetKind::mask ? FitnessType::mcc : FitnessType::mae;
  const auto type = parse_fitness_type(a.fitness);
  if (!type) throw UsageError("--fitness must be mcc or mae, got '" + a.fitness + "'");
  return *type;
}

}  // namespace cgpip
