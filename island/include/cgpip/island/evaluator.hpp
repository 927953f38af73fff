#pragma once
// Fitness evaluation of a decoded program on a set of images, one image after the other. Only the program's
// operations are computed (decoding already dropped inactive nodes and merged repeated ones); with the cache on,
// a costly operation whose subgraph was computed before on that image, by this or an earlier individual, is not
// computed again.
//
// Early rejection: given a bar (the fitness an offspring must reach to matter), the evaluator stops as soon as
// the images counted so far prove that the program cannot reach it (lowest_mcc_fitness for Type B, the error so
// far for Type A). It is exact: a program that can reach the bar is always evaluated to the end, so a search
// that passes the right bar makes the same choices with rejection on and off.
//
// A program evaluated lately is recalled rather than run again (program_memo.hpp): a complete evaluation under any
// bar, since an exact fitness above the bar loses every comparison that the bound it would have stopped at loses;
// a rejection under a bar that its bound still exceeds.

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "cgpip/island/evaluation.hpp"
#include "cgpip/island/fitness.hpp"
#include "cgpip/island/node_cache.hpp"
#include "cgpip/island/program_memo.hpp"

namespace cgpip {

struct EvaluatorOptions {
  bool cache = true;
  std::size_t cache_bytes = std::size_t{128} << 20;
  // Only operations whose estimated cost per call (function_costs.hpp) is at least this are cached: a map over
  // the pixels costs about as much to recompute as to fetch from memory, and would only push costly results out.
  double cache_min_us = 200;
  bool profile = false;  // time every function (EvaluatorStats::function_seconds)
  // Type B: how the images add up (fitness.hpp). Part of what a fitness means, so a job's islands and the server
  // that checks their claims must agree on it: it travels in the job's search settings.
  MccAggregate aggregate = MccAggregate::pooled;
  std::size_t memo_entries = 4096;  // programs whose evaluation is kept (program_memo.hpp); 0: none
};

// Each island's share of a cache budget for `islands` islands: the budget split evenly, and at most the default
// (bench_evaluator measured no gain from 512 MiB over 128 MiB on the reference workload, and a loss at 32 MiB).
inline std::size_t cache_bytes_per_island(std::size_t total_mb, int islands) {
  const std::size_t share = (total_mb << 20) / static_cast<std::size_t>(islands < 1 ? 1 : islands);
  return share < EvaluatorOptions{}.cache_bytes ? share : EvaluatorOptions{}.cache_bytes;
}

// No bar: evaluate every image.
inline constexpr double kNoBar = std::numeric_limits<double>::infinity();

// A detector's scores on one image set, with the polarity chosen on the training images: what the server
// reports and what an export states.
struct Scores {
  double fitness = 1.0;       // the engine's fitness (1 - |MCC| or MAE); on held-out images see below
  Confusion confusion;        // Type B, after inversion when the detector is inverted
  double mean_abs_error = 0;  // Type A
  double mcc() const { return confusion.mcc(); }
};

// The scores of an evaluation on the images that chose the polarity (`inverted`: the detector marks
// the background, so its confusion is swapped).
Scores scores_of(const Evaluation& e, bool inverted);
// The same on held-out images, where the polarity is fixed by training: a Type B fitness is 1 - MCC,
// which is what the exported code scores, not 1 - |MCC|.
Scores held_out_scores_of(const Evaluation& e, FitnessType type, bool inverted);

struct EvaluatorStats {
  std::uint64_t evaluations = 0;
  std::uint64_t operations_computed = 0;  // one per operation per image
  std::uint64_t operations_reused = 0;    // found in the cache, one per operation per image
  std::uint64_t active_operations = 0;    // summed over evaluations, for the mean program size
  std::uint64_t rejected = 0;             // evaluations stopped early
  std::uint64_t images_skipped = 0;       // images those did not run on
  std::uint64_t recalled = 0;             // evaluations found in the program memo, which ran on no image
  // With EvaluatorOptions::profile: calls and seconds per function index, over all images.
  std::vector<std::uint64_t> function_calls;
  std::vector<double> function_seconds;
};

// Adds the counters of `s` (not the profile) to `into`: totals over islands.
void add_counters(EvaluatorStats& into, const EvaluatorStats& s);

class Evaluator {
 public:
  // The samples must outlive the evaluator. Type B needs masks, Type A target images.
  Evaluator(std::span<const Sample> samples, FitnessType type, EvaluatorOptions options = {});

  // The program's fitness; with a finite bar, possibly a rejection (see above).
  Evaluation evaluate(const Phenotype& program, double bar = kNoBar);

  FitnessType type() const { return type_; }
  std::size_t sample_count() const { return samples_.size(); }
  int plane_count() const { return plane_count_; }
  const EvaluatorStats& stats() const { return stats_; }
  const NodeCache& cache() const { return cache_; }
  const ProgramMemo& memo() const { return memo_; }

 private:
  Evaluation evaluate_images(const Phenotype& program, double bar);
  cv::Mat compute(const Phenotype& program, int op, std::uint32_t sample, std::vector<cv::Mat>& memo);
  cv::Mat image(const Phenotype& program, const Operand& operand, std::uint32_t sample, std::vector<cv::Mat>& memo);

  std::span<const Sample> samples_;
  FitnessType type_;
  EvaluatorOptions options_;
  int plane_count_ = 0;
  std::vector<CountingMask> masks_;                                 // Type B
  std::vector<std::uint64_t> foreground_after_, background_after_;  // Type B: mask pixels after sample s
  std::vector<cv::Mat> targets8_;                                   // Type A targets as 8 bit
  std::uint64_t pixel_count_ = 0;
  std::vector<bool> cacheable_;  // per operation of the program being evaluated
  NodeCache cache_;
  ProgramMemo memo_;
  EvaluatorStats stats_;
};

}  // namespace cgpip
