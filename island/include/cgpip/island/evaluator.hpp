#pragma once
// Fitness evaluation of a decoded program on a set of images. Only the program's operations are
// computed (decoding already dropped inactive nodes and merged repeated ones); with the cache on, an
// operation whose subgraph was computed before, by this or an earlier individual, is not computed again.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "cgpip/island/fitness.hpp"
#include "cgpip/island/node_cache.hpp"

namespace cgpip {

struct EvaluatorOptions {
  bool cache = true;
  std::size_t cache_bytes = std::size_t{256} << 20;
  bool profile = false;  // time every function (EvaluatorStats::function_seconds)
};

struct Evaluation {
  double fitness = 1.0;
  Confusion confusion;        // Type B
  double mean_abs_error = 0;  // Type A
};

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
  std::uint64_t operations_computed = 0;  // one per operation per image set
  std::uint64_t operations_reused = 0;    // found in the cache
  std::uint64_t active_operations = 0;    // summed over evaluations, for the mean program size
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

  Evaluation evaluate(const Phenotype& program);
  // The program's output on every sample, before thresholding.
  SharedImageSet outputs(const Phenotype& program);

  FitnessType type() const { return type_; }
  std::size_t sample_count() const { return samples_.size(); }
  int plane_count() const { return plane_count_; }
  const EvaluatorStats& stats() const { return stats_; }
  const NodeCache& cache() const { return cache_; }

 private:
  SharedImageSet compute(const Phenotype& program, int op, std::vector<SharedImageSet>& memo);
  SharedImageSet image_set(const Phenotype& program, const Operand& operand, std::vector<SharedImageSet>& memo);

  std::span<const Sample> samples_;
  FitnessType type_;
  EvaluatorOptions options_;
  int plane_count_ = 0;
  std::vector<SharedImageSet> planes_;  // planes_[k] = plane k of every sample
  std::vector<cv::Mat> targets8_;       // Type A targets as 8 bit
  std::uint64_t pixel_count_ = 0;
  NodeCache cache_;
  EvaluatorStats stats_;
};

}  // namespace cgpip
