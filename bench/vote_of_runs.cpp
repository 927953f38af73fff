// Would a vote of several runs' detectors carry to new images better than one run? Re-scores detectors that
// bench_segmentation saved (--save-genomes), without training again: for each task, each run's MCC on its held-out
// images, and the MCC of the pixel vote of the runs that held out the same images: a pixel is the object where at
// least half of them (or more than half) mark it. With --inner (the default) the held-out images are halves of the
// training images, as bench_segmentation --inner made them, so a choice made on this table never looks at the
// validation images; --validation scores on those instead, for reporting only.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include "cgpip/baselines/otsu_plane.hpp"
#include "cgpip/datasets/image_size.hpp"
#include "cgpip/functions/ops.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/genome/vote.hpp"
#include "cgpip/island/fitness.hpp"
#include "run_stats.hpp"
#include "segmentation_tasks.hpp"

using namespace cgpip;

namespace {

struct Scores {
  std::vector<double> single;  // each run's MCC on its held-out images
  // The votes': each fold's MCC on its held-out images, averaged over the folds as the runs' mean averages them.
  double at_least_half = 0, more_than_half = 0;
};

// The runs that held out `fold`'s images, from every folder, and their masks' vote there.
Scores score_task(const std::vector<Dataset>& folds, const std::vector<std::string>& dirs, const std::string& task,
                  const std::string& search, int runs) {
  Scores out;
  for (std::size_t f = 0; f < folds.size(); ++f) {
    Confusion half, majority;
    std::vector<Detector> detectors;
    std::vector<Phenotype> programs;  // decoded once, for every held-out image
    for (const std::string& dir : dirs)
      for (int r = 1; r <= runs; ++r)
        if (static_cast<std::size_t>(r - 1) % folds.size() == f) {
          detectors.push_back(load_detector(std::filesystem::path(dir) / bench::genome_file(task, search, r)).detector);
          programs.push_back(decode(detectors.back().genome));
        }
    std::vector<Confusion> each(detectors.size());
    const int n = static_cast<int>(detectors.size());
    for (const Sample& s : folds[f].validation) {
      std::vector<cv::Mat> masks;
      for (std::size_t k = 0; k < detectors.size(); ++k) {
        masks.push_back(detector_result(detectors[k], run_program(programs[k], s.planes)));
        each[k] += confusion_of_masks(masks.back(), s.target);
      }
      // The rule of a trained vote (genome/vote.hpp): at least half is its quorum, more than half one more.
      half += confusion_of_masks(ops::vote(masks, half_quorum(n)), s.target);
      majority += confusion_of_masks(ops::vote(masks, n / 2 + 1), s.target);
    }
    for (const Confusion& c : each) out.single.push_back(c.mcc());
    out.at_least_half += half.mcc() / static_cast<double>(folds.size());
    out.more_than_half += majority.mcc() / static_cast<double>(folds.size());
  }
  return out;
}

// The task's images as the runs saw them: the inner halves of its training images, or with `validation` the task
// itself, whose validation images then score every run.
std::vector<Dataset> folds_of(const bench::Task& t, const std::string& datasets, cv::Size size, bool validation) {
  LoadOptions load;
  load.resize = size;
  load.name_prefix = t.prefix;
  load.train_count = 10;
  load.validation_count = 10;
  const Dataset d = load_dataset(std::filesystem::path(datasets) / t.folder, load);
  return validation ? std::vector<Dataset>{d} : bench::inner_folds(d);
}

// Run r's saved vote, its programs decoded once, and the fold it trained on and held out.
struct SavedVote {
  const Dataset& fold;
  Vote vote;
  std::vector<Phenotype> programs;
};

SavedVote saved_vote(const std::vector<Dataset>& folds, const std::string& dir, const std::string& task,
                     const std::string& search, int r) {
  Vote vote = load_vote(std::filesystem::path(dir) / bench::genome_file(task, search, r)).vote;
  std::vector<Phenotype> programs = decode(vote);
  return {folds[static_cast<std::size_t>(r - 1) % folds.size()], std::move(vote), std::move(programs)};
}

// Two scores of each saved vote, run by run, and what to say of each run.
struct Paired {
  std::vector<double> saved, other;
  std::vector<std::string> detail;
};

// A saved vote against the same vote with one more member: Otsu on the best plane, fitted on the images the vote's
// members trained on (its plane and polarity; its threshold is each image's own), at the quorum of half of them
// all. Both on the held-out images of the vote's fold, pooled as the runs' table pools them.
Paired otsu_member(const std::vector<Dataset>& folds, const std::string& dir, const std::string& task,
                   const std::string& search, int runs) {
  Paired out;
  for (int r = 1; r <= runs; ++r) {
    const auto [fold, vote, programs] = saved_vote(folds, dir, task, search, r);
    const OtsuPlane otsu = fit_otsu_plane(fold.train);
    const int n = static_cast<int>(vote.members.size());
    Confusion saved, with_otsu;
    for (const Sample& s : fold.validation) {
      std::vector<cv::Mat> masks = member_masks(vote, programs, s.planes);
      saved += confusion_of_masks(ops::vote(masks, vote.quorum), s.target);
      masks.push_back(otsu_plane_mask(otsu, s));
      with_otsu += confusion_of_masks(ops::vote(masks, half_quorum(n + 1)), s.target);
    }
    out.saved.push_back(saved.mcc());
    out.other.push_back(with_otsu.mcc());
    char d[16];
    std::snprintf(d, sizeof d, "%+.3f", out.other.back() - out.saved.back());
    out.detail.emplace_back(d);
  }
  return out;
}

// A saved vote's quorum against the one its training images choose: the quorum whose vote has the highest mean
// per-image MCC on the images the vote's members trained on (the default search's fitness; ties to the quorum
// nearest half), each scored on the held-out images of its fold, pooled as the runs' table pools them.
Paired quorum_on_training(const std::vector<Dataset>& folds, const std::string& dir, const std::string& task,
                          const std::string& search, int runs) {
  Paired out;
  for (int r = 1; r <= runs; ++r) {
    const auto [fold, vote, programs] = saved_vote(folds, dir, task, search, r);
    const int n = static_cast<int>(vote.members.size());
    const auto masks_of = [&](const Sample& s) { return member_masks(vote, programs, s.planes); };
    std::vector<double> training(static_cast<std::size_t>(n) + 1, 0.0);
    for (const Sample& s : fold.train) {
      const std::vector<cv::Mat> masks = masks_of(s);
      for (int q = 1; q <= n; ++q)
        training[static_cast<std::size_t>(q)] += confusion_of_masks(ops::vote(masks, q), s.target).mcc();
    }
    int best = vote.quorum;
    for (int q = 1; q <= n; ++q) {
      const double t = training[static_cast<std::size_t>(q)], b = training[static_cast<std::size_t>(best)];
      if (t > b || (t == b && std::abs(q - half_quorum(n)) < std::abs(best - half_quorum(n)))) best = q;
    }
    Confusion saved, chosen;
    for (const Sample& s : fold.validation) {
      const std::vector<cv::Mat> masks = masks_of(s);
      saved += confusion_of_masks(ops::vote(masks, vote.quorum), s.target);
      chosen += confusion_of_masks(ops::vote(masks, best), s.target);
    }
    out.saved.push_back(saved.mcc());
    out.other.push_back(chosen.mcc());
    out.detail.push_back(std::to_string(best));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The pixel vote of saved runs' detectors against the runs alone, on held-out images"};
  std::vector<std::string> dirs, only;
  std::string search = "default", datasets = std::string(CGPIP_SHARED_DIR) + "/datasets", size_text = "320x240";
  int runs = 4;
  bool validation = false;
  app.add_option("--genomes", dirs, "Folders of bench_segmentation --save-genomes detectors")->required();
  app.add_option("--search", search, "The search whose detectors to vote, as named in the files ('' for none)")
      ->capture_default_str();
  app.add_option("--runs", runs, "Runs per folder (seeds 1..N)")->capture_default_str()->check(CLI::Range(1, 1000));
  app.add_option("--datasets", datasets, "Folder holding the shared datasets")->capture_default_str();
  app.add_option("--size", size_text, "Images resized to WIDTHxHEIGHT, as the runs were")->capture_default_str();
  app.add_option("--only", only, "Only these tasks");
  app.add_flag("--validation", validation,
               "Score on the validation images (all runs) instead of the inner held-out halves; for reporting only");
  bool quorums = false;
  app.add_flag("--quorum-on-training", quorums,
               "The folder's saved votes (one folder): their own quorum against the one their training images "
               "choose, each on its held-out images");
  bool with_otsu = false;
  app.add_flag("--with-otsu", with_otsu,
               "The folder's saved votes (one folder) against the same votes with Otsu on the best plane, fitted on "
               "their training images, as one more member");
  CLI11_PARSE(app, argc, argv);
  const auto size = parse_image_size(size_text);
  if (!size) {
    std::fprintf(stderr, "--size must be WIDTHxHEIGHT, got '%s'\n", size_text.c_str());
    return 2;
  }

  if (with_otsu || quorums) {
    if (dirs.size() != 1 || (with_otsu && quorums)) {
      std::fprintf(stderr, "--with-otsu or --quorum-on-training takes one --genomes folder\n");
      return 2;
    }
    std::printf(with_otsu
                    ? "| task | saved vote, mean (worst) | with Otsu on the best plane as a member, mean (worst) | "
                      "difference, run by run |\n|---|---|---|---|\n"
                    : "| task | saved quorum, mean (worst) | quorum chosen on training, mean (worst) | quorums "
                      "chosen |\n|---|---|---|---|\n");
    std::vector<double> saved, other;
    for (const bench::Task& t : bench::kSegmentationTasks) {
      if (!only.empty() && std::find(only.begin(), only.end(), t.label) == only.end()) continue;
      Paired p;
      try {
        const std::vector<Dataset> folds = folds_of(t, datasets, *size, validation);
        p = with_otsu ? otsu_member(folds, dirs.front(), t.label, search, runs)
                      : quorum_on_training(folds, dirs.front(), t.label, search, runs);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_vote_of_runs: %s: %s\n", t.label.c_str(), e.what());
        return 1;
      }
      const bench::RunStats a = bench::run_stats(p.saved), b = bench::run_stats(p.other);
      std::string list;
      for (const std::string& d : p.detail) list += (list.empty() ? "" : " ") + d;
      std::printf("| %s | %.3f (%.3f) | %.3f (%.3f) | %s |\n", t.label.c_str(), a.mean, a.min, b.mean, b.min,
                  list.c_str());
      saved.push_back(a.mean), other.push_back(b.mean);
    }
    std::printf("| **mean over tasks** | **%.3f** | **%.3f** | |\n", bench::run_stats(saved).mean,
                bench::run_stats(other).mean);
    std::printf("\nsaved votes of search '%s' in %s, %d runs, scored on the %s\n", search.c_str(), dirs.front().c_str(),
                runs, validation ? "validation images" : "inner held-out halves of the training images");
    return 0;
  }

  std::printf("| task | runs alone, mean (worst) | vote, at least half | vote, more than half |\n|---|---|---|---|\n");
  std::vector<double> singles, worsts, halves, majorities;
  for (const bench::Task& t : bench::kSegmentationTasks) {
    if (!only.empty() && std::find(only.begin(), only.end(), t.label) == only.end()) continue;
    Scores s;
    try {
      s = score_task(folds_of(t, datasets, *size, validation), dirs, t.label, search, runs);
    } catch (const std::exception& e) {  // a missing dataset or detector file, named by the error
      std::fprintf(stderr, "bench_vote_of_runs: %s: %s\n", t.label.c_str(), e.what());
      return 1;
    }
    const bench::RunStats m = bench::run_stats(s.single);
    std::printf("| %s | %.3f (%.3f) | %.3f | %.3f |\n", t.label.c_str(), m.mean, m.min, s.at_least_half,
                s.more_than_half);
    singles.push_back(m.mean), worsts.push_back(m.min), halves.push_back(s.at_least_half),
        majorities.push_back(s.more_than_half);
  }
  std::printf("| **mean over tasks** | **%.3f** (%.3f) | **%.3f** | **%.3f** |\n", bench::run_stats(singles).mean,
              bench::run_stats(worsts).mean, bench::run_stats(halves).mean, bench::run_stats(majorities).mean);
  std::printf("\n%zu folder(s) of %d runs, search '%s', scored on the %s; %s\n", dirs.size(), runs, search.c_str(),
              validation ? "validation images" : "inner held-out halves of the training images",
              validation ? "every run votes" : "the runs that held out the same half vote together");
  return 0;
}
