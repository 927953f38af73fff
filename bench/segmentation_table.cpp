// The thesis' segmentation results (table 3.2, section 3.4.4) on data cgpip did not make: for each task of the
// shared datasets, a fixed split of 10 training and 10 validation images (fewer where the set is smaller),
// several independent CGP-IP runs with the same settings everywhere, and beside them the baselines a sceptical
// engineer tries first, fitted on the same training images:
//   - the best single plane with the best global threshold,
//   - Otsu's threshold (per image) on the best plane,
//   - a per-pixel random forest on the 7 planes (OpenCV ml::RTrees).
// Prints Markdown tables and one sentence per task; --json writes every figure.
//
// --ablation runs each lever of the search (search_settings.hpp) alone beside the thesis' search and the default
// (--ablation-over default: each lever added to the default instead),
// and prints a table of them. --inner replaces the validation images by halves of the training images (two folds,
// alternate runs), so that a choice between settings can be made without ever looking at the validation images.
// For the dsb2018 tasks, the detector's validation masks are also split into nuclei and matched against the
// instance labels (labels16/): AP at IoU 0.5.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cgpip/baselines/otsu_plane.hpp"
#include "cgpip/baselines/pixel_forest.hpp"
#include "cgpip/baselines/plane_threshold.hpp"
#include "cgpip/codegen/frame_timing.hpp"
#include "cgpip/codegen/prune.hpp"
#include "cgpip/datasets/image_size.hpp"
#include "cgpip/datasets/planes.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "cgpip/instances/instance_labels_file.hpp"
#include "cgpip/instances/label_instances.hpp"
#include "cgpip/instances/match_instances.hpp"
#include "cgpip/island/score_interval.hpp"
#include "cgpip/island/vote_scores.hpp"
#include "cgpip/training/run_training.hpp"
#include "run_stats.hpp"
#include "segmentation_tasks.hpp"

using namespace cgpip;
using bench::run_stats;

namespace {

// A measured run goes to its budget; Ctrl-C ends the whole bench.
const std::atomic<bool> kRunToBudget{false};

using bench::Task;

struct BaselineScore {
  std::string name, detail;
  Confusion validation;
  std::vector<Confusion> per_image;  // on each validation image, in order (under --inner: fold after fold)
  double seconds = 0;                // fit and score
};

struct RunScore {
  std::uint64_t seed = 0;
  // train_mcc: on every training image as loaded (not the photometric copies, and with the held-out ones)
  double val_mcc = 0, val_accuracy = 0, train_mcc = 0, pruned_val_mcc = 0;
  std::optional<double> ap50_components, ap50_watershed;  // dsb2018 tasks, on the validation images
  std::vector<Confusion> val_per_image;                   // on each validation image, in order
  std::vector<double> member_val_mcc;                     // a vote: each member alone
  std::string endpoints;                                  // of the detector, or of each member
  std::uint64_t evaluations = 0, evaluations_at_best = 0;
  int operations = 0, pruned_operations = 0;
  double seconds = 0, pruned_ms_per_frame = 0;
};

struct TaskResult {
  Task task;
  std::size_t train = 0, validation = 0;
  std::vector<BaselineScore> baselines;
  std::vector<RunScore> runs;
  std::optional<double> otsu_ap50_watershed;  // dsb2018: the Otsu baseline's masks split the same way
  // cgpip's runs against the best baseline on the same validation images; not under --inner, where runs
  // score different folds.
  std::optional<ScoreInterval> against_best;
};

// A search to compare: a name for the tables and its settings.
struct Config {
  std::string name;
  SearchSettings search;
  int vote = 1;     // TrainSettings::vote: a run is the vote of this many searches, sharing its budget
  int islands = 0;  // the islands of each search, when not the run's (--islands)
};

// The base search, then each lever the base lacks added to it alone, then every lever, then the default where it
// is none of those. Over the thesis this is the ablation; over the default it is the next greedy step.
// `prices`: one more search each, the base with parsimony at that price an operation.
// `member_islands`: each vote once more, its searches on that many islands each instead of the run's.
std::vector<Config> ablation_configs(const std::string& base_name, const std::vector<double>& prices,
                                     const std::vector<int>& votes, int member_islands) {
  const SearchSettings base = *search_preset(base_name), all = SearchSettings::all_levers();
  const std::string prefix = base_name == "thesis" ? "+ " : base_name + " + ";
  std::vector<Config> c = {{base_name, base}};
  SearchSettings s = base;
  if (!(s.endpoints == all.endpoints)) {
    s.endpoints = all.endpoints;
    c.push_back({prefix + "endpoints", s});
  }
  s = base;
  if (!s.parsimony) {
    s.parsimony = true;
    c.push_back({prefix + "parsimony", s});
  }
  s = base;
  if (s.augment != all.augment) {
    s.augment = all.augment;
    c.push_back({prefix + "photometric copies", s});
  }
  s = base;
  if (s.mirror == 0) {  // no preset mirrors yet: the lever on its own, one left-right copy
    s.mirror = 1;
    c.push_back({prefix + "mirror copies", s});
  }
  s = base;
  if (s.selection_share != all.selection_share) {
    s.selection_share = all.selection_share;
    c.push_back({prefix + "selection", s});
  }
  s = base;
  if (s.aggregate != all.aggregate) {
    s.aggregate = all.aggregate;
    c.push_back({prefix + "per-image fitness", s});
  }
  // The vote is of cgpip train, not of a search's settings: the base search as the members of votes of these sizes,
  // at the quorum of half (docs/generalisation.md).
  if (base_name != "thesis")
    for (const int n : votes) {
      c.push_back({prefix + "vote of " + std::to_string(n), base, n});
      if (member_islands > 0)
        c.push_back({prefix + "vote of " + std::to_string(n) + " on " + std::to_string(member_islands) +
                         (member_islands == 1 ? " island each" : " islands each"),
                     base, n, member_islands});
      // Each member also holds out its own share of the images (its seed picks them) and returns, of its bests,
      // the one best there: the members see different images, and each stops where its held-out images say.
      if (base.selection_share != all.selection_share) {
        SearchSettings held = base;
        held.selection_share = all.selection_share;
        c.push_back({prefix + "vote of " + std::to_string(n) + " + selection", held, n});
      }
    }
  for (const double price : prices) {
    s = base;
    s.parsimony = true;
    s.parsimony_price = price;
    char name[64];
    std::snprintf(name, sizeof name, "%sparsimony at %g an operation", prefix.c_str(), price);
    c.push_back({name, s});
  }
  const auto listed = [&](const SearchSettings& x) {
    return std::any_of(c.begin(), c.end(), [&](const Config& k) { return k.search == x; });
  };
  if (!listed(all)) c.push_back({"all levers", all});
  if (!listed(SearchSettings::generalising())) c.push_back({"default", SearchSettings::generalising()});
  return c;
}

// The instance labels of a dsb2018 sample (labels16/<stem>.png beside images/), at the sample's size.
std::optional<std::filesystem::path> labels_of(const Sample& s) {
  const std::filesystem::path p = s.image_path.parent_path().parent_path() / "labels16" / (s.name + ".png");
  if (!std::filesystem::exists(p)) return std::nullopt;
  return p;
}

// Mean AP at IoU 0.5 of masks against the samples' instance labels; nullopt when a sample has none.
std::optional<double> ap50(const std::vector<cv::Mat>& masks, std::span<const Sample> samples,
                           instances::InstanceMethod method) {
  std::vector<instances::InstanceCounts> counts;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto path = labels_of(samples[i]);
    if (!path) return std::nullopt;
    const cv::Mat truth = instances::read_instance_labels(*path, samples[i].target.size());
    counts.push_back(instances::match_instances(instances::label_instances(masks[i], method), truth));
  }
  return instances::mean_ap(counts);
}

template <class Fit>
BaselineScore timed_baseline(const std::string& name, Fit&& fit) {
  const auto t0 = std::chrono::steady_clock::now();
  BaselineScore b = fit();
  b.name = name;
  b.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return b;
}

// Each validation image scored alone, so that the paired bootstrap can draw the images again.
template <class Score>
std::vector<Confusion> per_image(const Dataset& d, Score&& score) {
  std::vector<Confusion> out;
  for (const Sample& v : d.validation) out.push_back(score(std::span<const Sample>(&v, 1)));
  return out;
}

std::vector<BaselineScore> baselines(const Dataset& d) {
  const auto plane_name = [](int k) { return std::string(colour_plane_names()[static_cast<std::size_t>(k)]); };
  std::vector<BaselineScore> out;
  out.push_back(timed_baseline("plane + threshold", [&] {
    const PlaneThreshold p = fit_plane_threshold(d.train);
    return BaselineScore{"", plane_name(p.plane) + (p.inverted ? " <= " : " > ") + std::to_string(p.threshold),
                         score_plane_threshold(p, d.validation),
                         per_image(d, [&](std::span<const Sample> v) { return score_plane_threshold(p, v); })};
  }));
  out.push_back(timed_baseline("Otsu on best plane", [&] {  // also used for AP50 below: keep second
    const OtsuPlane p = fit_otsu_plane(d.train);
    return BaselineScore{"", plane_name(p.plane) + (p.inverted ? ", inverted" : ""), score_otsu_plane(p, d.validation),
                         per_image(d, [&](std::span<const Sample> v) { return score_otsu_plane(p, v); })};
  }));
  out.push_back(timed_baseline("RTrees on 7 planes", [&] {
    const PixelForestOptions o;
    const PixelForest f = PixelForest::fit(d.train, o);
    char detail[96];
    std::snprintf(detail, sizeof detail, "%d trees, depth %d, p > %.2f", o.trees, o.max_depth, f.threshold());
    return BaselineScore{"", detail, f.score(d.validation),
                         per_image(d, [&](std::span<const Sample> v) { return f.score(v); })};
  }));
  return out;
}

// The run's detector, pruned against the training images as `cgpip export` prunes it (a vote member by member),
// then timed on one validation frame: the filter a robot would run.
RunScore score_run(const Dataset& d, const TrainResult& r, cv::Size size) {
  RunScore s;
  const Vote vote = trained_vote(r);
  const std::vector<Phenotype> programs = decode(vote);
  const VoteOnImages val = vote_on_images(vote, programs, d.validation);
  s.val_mcc = val.pooled.mcc();
  s.val_accuracy = val.pooled.accuracy();
  s.val_per_image = val.per_image;
  // The masks the bootstrap resamples must be the ones the run was scored by.
  if (r.vote.empty() && !(val.pooled == r.best.validation.confusion))
    throw std::logic_error("the best's masks do not add up to its validation score");
  s.train_mcc = vote_on_images(vote, programs, d.train).pooled.mcc();
  for (std::size_t i = 0; i < vote.members.size(); ++i) {
    const Vote alone = Vote::of(vote.members[i]);
    if (!vote.single())
      s.member_val_mcc.push_back(vote_on_images(alone, std::span(programs).subspan(i, 1), d.validation).pooled.mcc());
    s.endpoints += (i ? "+" : "") + std::string(to_string(vote.members[i].genome.endpoint.kind));
  }
  if (labels_of(d.validation.front())) {
    s.ap50_components = ap50(val.masks, d.validation, instances::InstanceMethod::components);
    s.ap50_watershed = ap50(val.masks, d.validation, instances::InstanceMethod::watershed);
  }
  std::vector<const JobSnapshot*> members;
  for (const TrainResult& m : r.vote) members.push_back(&m.best);
  const JobSnapshot totals = members.empty() ? r.best : vote_totals(members);
  s.evaluations = totals.evaluations;
  s.evaluations_at_best = totals.evaluations_at_best;
  s.seconds = totals.seconds;
  Evaluator train_eval(d.train, FitnessType::mcc);
  Vote pruned = vote;
  for (Detector& m : pruned.members) {
    const codegen::PruneResult p = codegen::prune(m.genome, train_eval);
    s.operations += p.operations_before;
    s.pruned_operations += p.operations_after;
    m.genome = p.genome;
    // Pruning keeps |MCC| on the training images; the polarity is the pruned program's own.
    m.inverted = train_eval.evaluate(decode(m.genome)).confusion.mcc() < 0;
  }
  const std::vector<Phenotype> pruned_programs = decode(pruned);
  s.pruned_val_mcc = vote_on_images(pruned, pruned_programs, d.validation).pooled.mcc();
  // The planes are made once a frame, whatever the number of members.
  std::vector<const Phenotype*> timed;
  for (const Phenotype& p : pruned_programs) timed.push_back(&p);
  const std::vector<codegen::FrameTiming> t = codegen::time_per_frame(timed, d.validation.front().frame, size, 0.3);
  s.pruned_ms_per_frame = t.front().planes_ms;
  for (const codegen::FrameTiming& m : t) s.pruned_ms_per_frame += m.program_ms;
  return s;
}

std::string fixed(double v, int digits = 3) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// ", members 0.312 0.120 ..." for a vote, each member alone on the same images; empty for one detector.
std::string members_text(const std::vector<double>& mcc) {
  std::string t;
  for (const double m : mcc) t += (t.empty() ? ", members " : " ") + fixed(m);
  return t;
}

const BaselineScore& best_baseline(const TaskResult& t) {
  return *std::max_element(t.baselines.begin(), t.baselines.end(),
                           [](const auto& a, const auto& b) { return a.validation.mcc() < b.validation.mcc(); });
}

// The runs against the best baseline, the validation images redrawn (island/score_interval.hpp).
ScoreInterval against_best(const TaskResult& t) {
  std::vector<std::vector<Confusion>> runs;
  for (const RunScore& r : t.runs) runs.push_back(r.val_per_image);
  return paired_mcc_interval(runs, best_baseline(t).per_image);
}

// Whether the images could account for the difference: the interval of the paired bootstrap.
std::string interval_text(const ScoreInterval& p) {
  return std::string(reading(p)) + (p.low > 0 || p.high < 0 ? " it" : " from it") + " over the " +
         std::to_string(p.images) + " validation images drawn again (95% of the resampled differences in " +
         fixed(p.low) + ".." + fixed(p.high) + ")";
}

// Where cgpip stands on a task, from the figures: its mean validation MCC against the best baseline.
std::string verdict(const TaskResult& t) {
  std::vector<double> mcc;
  for (const RunScore& r : t.runs) mcc.push_back(r.val_mcc);
  const bench::RunStats m = run_stats(mcc);
  const BaselineScore* best = &best_baseline(t);
  const double margin = m.mean - best->validation.mcc();
  std::string s = t.task.label + ": cgpip's mean validation MCC " + fixed(m.mean) + " is ";
  if (margin > 0) {
    s += "above every baseline, by " + fixed(margin) + " over the best (" + best->name + ", " +
         fixed(best->validation.mcc()) + ")";
    s += m.min > best->validation.mcc() ? "; every run beats it." : "; its worst run (" + fixed(m.min) + ") does not.";
  } else {
    s += "below " + best->name + " (" + fixed(best->validation.mcc()) + ") by " + fixed(-margin) +
         (m.max > best->validation.mcc() ? "; its best run (" + fixed(m.max) + ") is above it."
                                         : "; no run reaches it.");
  }
  if (t.against_best) s += " The mean is " + interval_text(*t.against_best) + ".";
  return s;
}

void print_tables(const std::vector<TaskResult>& results) {
  std::printf("Validation MCC (higher is better; cgpip: mean, min..max over runs)\n\n");
  std::printf(
      "| task | train/val | cgpip mean ± sd | cgpip min..max | plane + threshold | Otsu on best plane | RTrees on 7 "
      "planes "
      "| evaluations to best (mean) | pruned ops | pruned ms/frame |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const TaskResult& t : results) {
    std::vector<double> mcc, at_best, ops, ms;
    for (const RunScore& r : t.runs) {
      mcc.push_back(r.val_mcc);
      at_best.push_back(static_cast<double>(r.evaluations_at_best));
      ops.push_back(r.pruned_operations);
      ms.push_back(r.pruned_ms_per_frame);
    }
    const auto m = run_stats(mcc);
    std::printf("| %s | %zu/%zu | **%.3f** ± %.3f | %.3f..%.3f | %.3f | %.3f | %.3f | %.0f | %.1f | %.2f |\n",
                t.task.label.c_str(), t.train, t.validation, m.mean, m.sd, m.min, m.max,
                t.baselines[0].validation.mcc(), t.baselines[1].validation.mcc(), t.baselines[2].validation.mcc(),
                run_stats(at_best).mean, run_stats(ops).mean, run_stats(ms).mean);
  }
  // The thesis' own segmentation table is on data that is not public (Mars rover panorama, 6 training and
  // 2 validation images): a scale to read the figures above by, not a comparison on the same task.
  std::printf(
      "\nthesis table 3.2 (Mars rock/sand, another dataset): MCC mean 0.78, min 0.61, max 0.86, std. dev. 0.07; "
      "accuracy mean 0.903; 8,538 evaluations to convergence on average; filters run within 2 ms\n");
  std::printf("\nValidation accuracy (fraction of pixels right)\n\n");
  std::printf(
      "| task | cgpip mean | cgpip min..max | plane + threshold | Otsu on best plane | RTrees on 7 planes | baselines "
      "chosen |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const TaskResult& t : results) {
    std::vector<double> acc;
    for (const RunScore& r : t.runs) acc.push_back(r.val_accuracy);
    const auto a = run_stats(acc);
    std::string chosen;
    for (const BaselineScore& b : t.baselines) chosen += (chosen.empty() ? "" : "; ") + b.detail;
    std::printf("| %s | %.3f | %.3f..%.3f | %.3f | %.3f | %.3f | %s |\n", t.task.label.c_str(), a.mean, a.min, a.max,
                t.baselines[0].validation.accuracy(), t.baselines[1].validation.accuracy(),
                t.baselines[2].validation.accuracy(), chosen.c_str());
  }
  if (std::any_of(results.begin(), results.end(), [](const TaskResult& t) { return t.against_best.has_value(); })) {
    std::printf(
        "\nAgainst the best baseline on the same images: cgpip's mean validation MCC over runs minus the baseline's, "
        "and the central 95%% of that difference when the validation images are drawn again with replacement "
        "(paired bootstrap, %d draws; the images' share of the uncertainty, not the runs')\n\n",
        kDefaultResamples);
    std::printf("| task | best baseline | cgpip − baseline | 95%% of the redrawn differences | images | reading |\n");
    std::printf("|---|---|---|---|---|---|\n");
    for (const TaskResult& t : results) {
      if (!t.against_best) continue;
      const ScoreInterval& p = *t.against_best;
      const BaselineScore& b = best_baseline(t);
      std::printf("| %s | %s (%.3f) | %+.3f | %+.3f..%+.3f | %zu | %s |\n", t.task.label.c_str(), b.name.c_str(),
                  b.validation.mcc(), p.value, p.low, p.high, p.images, reading(p));
    }
  }
  std::printf("\n");
  for (const TaskResult& t : results) std::printf("- %s\n", verdict(t).c_str());
}

nlohmann::json to_json(const TaskResult& t) {
  nlohmann::json runs = nlohmann::json::array(), base = nlohmann::json::array();
  std::vector<double> mcc, acc;
  for (const RunScore& r : t.runs) {
    mcc.push_back(r.val_mcc), acc.push_back(r.val_accuracy);
    runs.push_back({{"seed", r.seed},
                    {"validation_mcc", r.val_mcc},
                    {"validation_accuracy", r.val_accuracy},
                    {"training_mcc", r.train_mcc},
                    {"pruned_validation_mcc", r.pruned_val_mcc},
                    {"evaluations", r.evaluations},
                    {"evaluations_at_best", r.evaluations_at_best},
                    {"operations", r.operations},
                    {"pruned_operations", r.pruned_operations},
                    {"seconds", r.seconds},
                    {"pruned_ms_per_frame", r.pruned_ms_per_frame},
                    {"ap50_components", r.ap50_components ? nlohmann::json(*r.ap50_components) : nlohmann::json()},
                    {"ap50_watershed", r.ap50_watershed ? nlohmann::json(*r.ap50_watershed) : nlohmann::json()},
                    {"endpoints", r.endpoints},
                    {"member_validation_mcc", r.member_val_mcc}});
  }
  for (const BaselineScore& b : t.baselines)
    base.push_back({{"name", b.name},
                    {"chosen", b.detail},
                    {"validation_mcc", b.validation.mcc()},
                    {"validation_accuracy", b.validation.accuracy()},
                    {"seconds", b.seconds}});
  return {{"task", t.task.label},
          {"folder", t.task.folder},
          {"prefix", t.task.prefix},
          {"train_images", t.train},
          {"validation_images", t.validation},
          {"cgpip",
           {{"validation_mcc", bench::to_json(run_stats(mcc))},
            {"validation_accuracy", bench::to_json(run_stats(acc))},
            {"runs", runs}}},
          {"baselines", base},
          {"against_best_baseline", t.against_best ? nlohmann::json{{"baseline", best_baseline(t).name},
                                                                    {"difference", t.against_best->value},
                                                                    {"low", t.against_best->low},
                                                                    {"high", t.against_best->high},
                                                                    {"resamples", t.against_best->resamples},
                                                                    {"images", t.against_best->images}}
                                                   : nlohmann::json()},
          {"verdict", verdict(t)}};
}

// Each lever alone against the thesis' search: mean and worst validation MCC, and the mean gap between the
// training and the validation MCC, per task and over all tasks.
void print_ablation(const std::vector<Config>& configs, const std::vector<std::vector<TaskResult>>& results,
                    bool inner) {
  const char* held = inner ? "inner held-out training images" : "validation images";
  std::printf("\nAblation: MCC on the %s, mean (worst run) over runs; gap = training MCC − that MCC\n\n", held);
  std::printf("| task |");
  for (const Config& c : configs) std::printf(" %s | gap |", c.name.c_str());
  std::printf("\n|---|");
  for (std::size_t i = 0; i < configs.size(); ++i) std::printf("---|---|");
  std::printf("\n");
  std::vector<std::vector<double>> means(configs.size()), worsts(configs.size()), gaps(configs.size());
  for (std::size_t t = 0; t < results.front().size(); ++t) {
    std::printf("| %s |", results.front()[t].task.label.c_str());
    for (std::size_t c = 0; c < configs.size(); ++c) {
      std::vector<double> mcc, gap;
      for (const RunScore& r : results[c][t].runs) mcc.push_back(r.val_mcc), gap.push_back(r.train_mcc - r.val_mcc);
      const auto m = run_stats(mcc);
      const double g = run_stats(gap).mean;
      means[c].push_back(m.mean), worsts[c].push_back(m.min), gaps[c].push_back(g);
      std::printf(" %.3f (%.3f) | %.3f |", m.mean, m.min, g);
    }
    std::printf("\n");
  }
  std::printf("| **mean over tasks** |");
  for (std::size_t c = 0; c < configs.size(); ++c)
    std::printf(" **%.3f** (%.3f) | %.3f |", run_stats(means[c]).mean, run_stats(worsts[c]).mean,
                run_stats(gaps[c]).mean);
  std::printf("\n\nsearches: ");
  for (std::size_t c = 0; c < configs.size(); ++c)
    std::printf("%s%s = %s%s", c ? "; " : "", configs[c].name.c_str(), describe(configs[c].search).c_str(),
                configs[c].vote > 1 ? (", a vote of " + std::to_string(configs[c].vote) +
                                       " such searches at a quorum of " + std::to_string(half_quorum(configs[c].vote)) +
                                       ", each with 1/" + std::to_string(configs[c].vote) + " of the budget" +
                                       (configs[c].islands > 0 ? " on " + std::to_string(configs[c].islands) +
                                                                     (configs[c].islands == 1 ? " island" : " islands")
                                                               : std::string()))
                                          .c_str()
                                    : "");
  std::printf("\n");
}

// AP at IoU 0.5 of the nuclei, beside the pixel MCC, where instance labels exist.
void print_instances(const std::vector<TaskResult>& results) {
  bool any = false;
  for (const TaskResult& t : results) any = any || t.otsu_ap50_watershed.has_value();
  if (!any) return;
  std::printf(
      "\nInstances (dsb2018): AP at IoU 0.5 on the validation images, mean (min..max) over runs; the mask split into "
      "nuclei by connected components or by a marker-controlled watershed\n\n");
  std::printf(
      "| task | pixel MCC | AP50 components | AP50 watershed | Otsu on best plane, AP50 watershed |\n"
      "|---|---|---|---|---|\n");
  for (const TaskResult& t : results) {
    if (!t.otsu_ap50_watershed) continue;
    std::vector<double> mcc, comp, water;
    for (const RunScore& r : t.runs) {
      mcc.push_back(r.val_mcc);
      if (r.ap50_components) comp.push_back(*r.ap50_components);
      if (r.ap50_watershed) water.push_back(*r.ap50_watershed);
    }
    const auto m = run_stats(mcc), c = run_stats(comp), w = run_stats(water);
    std::printf("| %s | %.3f | %.3f (%.3f..%.3f) | %.3f (%.3f..%.3f) | %.3f |\n", t.task.label.c_str(), m.mean, c.mean,
                c.min, c.max, w.mean, w.min, w.max, *t.otsu_ap50_watershed);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Validation MCC and accuracy of CGP-IP against simple baselines on the shared segmentation datasets"};
  std::string shared = std::string(CGPIP_SHARED_DIR) + "/datasets", size_text = "320x240", json_path, genomes_dir;
  int runs = 5;
  TrainSettings s;
  s.stop.max_evaluations = 30000;  // about 50 s a run on 2 cores: 5 runs of 8 tasks in ~30 minutes
  s.islands = 8;
  s.graph_length = 50;
  s.fitness = FitnessType::mcc;
  s.progress = false;
  std::vector<std::string> only;
  std::string preset = "default";
  std::optional<std::string> endpoints, parsimony, per_image;
  std::optional<int> augment, mirror;
  std::optional<double> selection_share, parsimony_price;
  std::vector<double> prices;
  bool ablation = false, inner = false;
  std::vector<std::string> config_names;
  std::string ablation_over = "thesis";
  app.add_option("--datasets", shared, "Folder holding the shared datasets")->capture_default_str();
  app.add_option("--runs", runs, "Independent runs per task (seeds 1..N)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--max-evals", s.stop.max_evaluations, "Evaluation budget per run")->capture_default_str();
  app.add_option("--islands", s.islands, "Islands per run")->capture_default_str()->check(CLI::Range(1, 256));
  app.add_option("--size", size_text, "Every image is resized to WxH")->capture_default_str();
  app.add_option("--only", only, "Run only the tasks with these labels (e.g. \"dsb2018 stained\")");
  app.add_option("--json", json_path, "Also write every figure to this JSON file");
  app.add_option("--save-genomes", genomes_dir, "Write each run's best genome to this folder");
  app.add_option("--preset", preset, "The search: default, thesis or all (every lever)")
      ->capture_default_str()
      ->check(CLI::IsMember({"default", "thesis", "all"}));
  app.add_option("--endpoints", endpoints, "Endpoints the evolution may choose, over the preset");
  app.add_option("--parsimony", parsimony, "on or off, over the preset")->check(CLI::IsMember({"on", "off"}));
  app.add_option("--parsimony-price", parsimony_price,
                 "With parsimony, the training fitness each added operation must buy, over the preset")
      ->check(CLI::Range(0.0, SearchSettings::kMaxParsimonyPrice));
  app.add_option("--prices", prices,
                 "With --ablation: also run the base search with parsimony at each of these prices an operation")
      ->check(CLI::Range(0.0, SearchSettings::kMaxParsimonyPrice));
  app.add_option("--augment", augment, "Photometric copies per training image, over the preset")
      ->check(CLI::Range(0, SearchSettings::kMaxAugment));
  app.add_option("--mirror", mirror,
                 "Mirror copies per training image (1 left-right, 2 also upside down, 3 also both), over the preset")
      ->check(CLI::Range(0, SearchSettings::kMaxMirror));
  app.add_option("--select-share", selection_share, "Share of training images held out for selection, over the preset")
      ->check(CLI::Range(0.0, SearchSettings::kMaxSelectionShare));
  app.add_option("--per-image", per_image, "on or off, over the preset: the fitness is the mean of each image's MCC")
      ->check(CLI::IsMember({"on", "off"}));
  bool ap50_fitness = false;
  app.add_flag("--ap50-fitness", ap50_fitness,
               "Over the preset: the fitness is 1 - mean AP50 of the mask's connected components against the tasks' "
               "instance labels (the dsb2018 tasks have them)")
      ->excludes("--per-image");
  int vote = 1;
  app.add_option("--vote", vote,
                 "Each run is a vote of this many independent searches, each with its share of --max-evals")
      ->capture_default_str()
      ->check(CLI::Range(1, kMaxVoters));
  std::vector<int> votes = {kDefaultVote};
  app.add_option("--votes", votes,
                 "With --ablation over a search other than the thesis': the votes of these many searches to add")
      ->capture_default_str()
      ->check(CLI::Range(2, kMaxVoters));
  int member_islands = 0;
  app.add_option("--member-islands", member_islands,
                 "With --ablation over the default: each vote once more, its searches on this many islands each "
                 "(fewer, longer island runs at the same budget) instead of --islands")
      ->check(CLI::Range(1, 256));
  app.add_flag("--ablation", ablation,
               "Run the thesis' search, each lever alone and the default, side by side (ignores the search options)");
  app.add_option("--ablation-over", ablation_over,
                 "The search the ablation adds each lever to: thesis (each lever alone) or default (the next lever "
                 "to add to the default)")
      ->capture_default_str()
      ->check(CLI::IsMember({"default", "thesis", "all"}));
  app.add_option("--configs", config_names,
                 "With --ablation: run only the searches of these names, e.g. \"default\" \"default + endpoints\"");
  app.add_flag("--inner", inner,
               "Never load the validation images' scores: split the training images in two halves, and let odd runs "
               "train on the first and score on the second, even runs the other way round");
  CLI11_PARSE(app, argc, argv);
  const int run_islands = s.islands;
  const std::optional<cv::Size> parsed = parse_image_size(size_text);
  if (!parsed || parsed->width < 8 || parsed->height < 8) {
    std::fprintf(stderr, "--size: expected WxH of at least 8x8, e.g. 320x240, got '%s'\n", size_text.c_str());
    return 2;
  }
  const cv::Size size = *parsed;
  for (const std::string& o : only)
    if (std::none_of(bench::kSegmentationTasks.begin(), bench::kSegmentationTasks.end(),
                     [&](const Task& t) { return t.label == o; })) {
      std::fprintf(stderr, "--only: no task \"%s\"; the tasks are:", o.c_str());
      for (const Task& t : bench::kSegmentationTasks) std::fprintf(stderr, " \"%s\"", t.label.c_str());
      std::fprintf(stderr, "\n");
      return 2;
    }
  std::vector<Config> configs;
  if (ablation) {
    configs = ablation_configs(ablation_over, prices, votes, member_islands);
    if (!config_names.empty()) {
      for (const std::string& n : config_names)
        if (std::none_of(configs.begin(), configs.end(), [&](const Config& c) { return c.name == n; })) {
          std::fprintf(stderr, "--configs: no search \"%s\" in this ablation; it has:", n.c_str());
          for (const Config& c : configs) std::fprintf(stderr, " \"%s\"", c.name.c_str());
          std::fprintf(stderr, "\n");
          return 2;
        }
      std::erase_if(configs, [&](const Config& c) {
        return std::find(config_names.begin(), config_names.end(), c.name) == config_names.end();
      });
    }
  } else {
    SearchSettings search = *search_preset(preset);
    if (endpoints) {
      const auto kinds = EndpointKinds::parse(*endpoints);
      if (!kinds) {
        std::fprintf(stderr, "--endpoints: expected a list of genome-threshold, otsu and adaptive, got '%s'\n",
                     endpoints->c_str());
        return 2;
      }
      search.endpoints = *kinds;
    }
    if (parsimony) search.parsimony = *parsimony == "on";
    if (parsimony_price) search.parsimony_price = *parsimony_price;
    if (augment) search.augment = *augment;
    if (mirror) search.mirror = *mirror;
    if (selection_share) search.selection_share = *selection_share;
    if (per_image) search.aggregate = *per_image == "on" ? MccAggregate::per_image : MccAggregate::pooled;
    if (ap50_fitness) search.aggregate = MccAggregate::ap50;
    configs.push_back({vote > 1 ? preset + " + vote of " + std::to_string(vote) : preset, search, vote});
  }

  std::vector<std::vector<TaskResult>> results(configs.size());
  for (const Task& task : bench::kSegmentationTasks) {
    if (!only.empty() && std::find(only.begin(), only.end(), task.label) == only.end()) continue;
    LoadOptions load;
    load.resize = size;
    load.name_prefix = task.prefix;
    load.train_count = 10;
    load.validation_count = 10;
    Dataset d;
    try {
      d = load_dataset(shared + "/" + task.folder, load);
    } catch (const DatasetError& e) {
      std::fprintf(stderr, "%s: %s\n", task.label.c_str(), e.what());
      return 1;
    }
    // The datasets the runs score on: the task itself, or with --inner its training images in two folds, each
    // half trained on and scored on in turn (run r uses fold (r - 1) % 2), so that every training image is
    // held out by some runs and the choice does not rest on one split.
    const std::vector<Dataset> folds = inner ? bench::inner_folds(d) : std::vector<Dataset>{d};
    // Each baseline is fitted on each fold's training images; its confusions on the folds' held-out images add up.
    std::vector<BaselineScore> base;
    for (const Dataset& f : folds) {
      const std::vector<BaselineScore> fb = baselines(f);
      if (base.empty()) {
        base = fb;
        continue;
      }
      for (std::size_t i = 0; i < base.size(); ++i) {
        base[i].validation += fb[i].validation;
        base[i].detail += " | " + fb[i].detail;
        base[i].seconds += fb[i].seconds;
        base[i].per_image.insert(base[i].per_image.end(), fb[i].per_image.begin(), fb[i].per_image.end());
      }
    }
    for (const BaselineScore& b : base)
      std::fprintf(stderr, "%s: %s (%s) validation MCC %.3f, %.1f s\n", task.label.c_str(), b.name.c_str(),
                   b.detail.c_str(), b.validation.mcc(), b.seconds);
    std::optional<double> otsu_ap;
    if (labels_of(folds.front().validation.front())) {
      std::vector<cv::Mat> masks;
      std::vector<Sample> held;
      for (const Dataset& f : folds) {
        const OtsuPlane otsu = fit_otsu_plane(f.train);
        for (const Sample& v : f.validation) masks.push_back(otsu_plane_mask(otsu, v)), held.push_back(v);
      }
      otsu_ap = ap50(masks, held, instances::InstanceMethod::watershed);
    }
    for (std::size_t c = 0; c < configs.size(); ++c) {
      TaskResult tr{task, folds.front().train.size(), folds.front().validation.size(), base, {}, otsu_ap, std::nullopt};
      s.search = configs[c].search;
      s.vote = configs[c].vote;
      s.islands = configs[c].islands > 0 ? configs[c].islands : run_islands;
      for (int r = 1; r <= runs; ++r) {
        s.seed = static_cast<std::uint64_t>(r);
        const Dataset& fold = folds[static_cast<std::size_t>(r - 1) % folds.size()];
        const TrainResult run = run_training(fold, s, kRunToBudget);
        RunScore rs = score_run(fold, run, size);
        rs.seed = s.seed;
        if (!genomes_dir.empty()) {
          std::filesystem::create_directories(genomes_dir);
          save_vote(std::filesystem::path(genomes_dir) /
                        bench::genome_file(task.label, configs.size() > 1 ? configs[c].name : "", r),
                    trained_vote(run), {{"validation_mcc", rs.val_mcc}});
        }
        std::fprintf(stderr,
                     "%s [%s] run %d: validation MCC %.3f (pruned %.3f)%s, training MCC %.3f, endpoint %s, best at "
                     "%llu of %llu evaluations, %d -> %d operations, %.2f ms/frame, %.0f s\n",
                     task.label.c_str(), configs[c].name.c_str(), r, rs.val_mcc, rs.pruned_val_mcc,
                     members_text(rs.member_val_mcc).c_str(), rs.train_mcc, rs.endpoints.c_str(),
                     static_cast<unsigned long long>(rs.evaluations_at_best),
                     static_cast<unsigned long long>(rs.evaluations), rs.operations, rs.pruned_operations,
                     rs.pruned_ms_per_frame, rs.seconds);
        tr.runs.push_back(rs);
      }
      if (!inner) tr.against_best = against_best(tr);
      results[c].push_back(std::move(tr));
    }
  }

  // The main tables are those of the default search when an ablation ran it, else of the last search.
  std::size_t main_index = configs.size() - 1;
  for (std::size_t c = 0; c < configs.size(); ++c)
    if (ablation && configs[c].search == SearchSettings::generalising() && configs[c].vote == 1) main_index = c;
  const std::vector<TaskResult>& main_results = results[main_index];
  if (inner)
    std::printf(
        "Inner protocol: each task's training images in two halves; odd runs trained on the first and scored on "
        "the second, even runs the other way round (baselines: fitted on each half, scored on the other, pooled); "
        "no validation image was used.\n\n");
  print_tables(main_results);
  print_instances(main_results);
  if (configs.size() > 1) print_ablation(configs, results, inner);
  std::printf(
      "\nsettings: %d islands, graph length 50, MCC fitness, runs with seeds 1..%d, budget %llu evaluations per "
      "run, images resized to %dx%d, datasets from %s; search: %s; baselines fitted on the training images only; "
      "time per frame of the pruned filter on one core, frame to mask at %dx%d\n",
      run_islands, runs, static_cast<unsigned long long>(s.stop.max_evaluations), size.width, size.height,
      shared.c_str(), describe(configs[main_index].search).c_str(), size.width, size.height);

  if (!json_path.empty()) {
    nlohmann::json j;
    j["settings"] = {{"islands", run_islands},
                     {"graph_length", s.graph_length},
                     {"runs", runs},
                     {"max_evaluations", s.stop.max_evaluations},
                     {"size", {size.width, size.height}},
                     {"datasets", shared},
                     {"inner", inner},
                     {"vote", configs[main_index].vote},
                     {"ablation_over", ablation ? nlohmann::json(ablation_over) : nlohmann::json()},
                     {"search", describe(configs[main_index].search)}};
    j["tasks"] = nlohmann::json::array();
    for (const TaskResult& t : main_results) j["tasks"].push_back(to_json(t));
    if (configs.size() > 1) {
      j["ablation"] = nlohmann::json::array();
      for (std::size_t c = 0; c < configs.size(); ++c) {
        nlohmann::json tasks = nlohmann::json::array();
        for (const TaskResult& t : results[c]) tasks.push_back(to_json(t));
        j["ablation"].push_back({{"name", configs[c].name},
                                 {"search", describe(configs[c].search)},
                                 {"vote", configs[c].vote},
                                 {"islands", configs[c].islands > 0 ? configs[c].islands : run_islands},
                                 {"tasks", tasks}});
      }
    }
    std::ofstream(json_path) << j.dump(2) << "\n";
  }
  return 0;
}
