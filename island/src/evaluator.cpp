#include "cgpip/island/evaluator.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

#include "cgpip/functions/function_costs.hpp"
#include "cgpip/functions/function_set.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/instances/label_instances.hpp"
#include "cgpip/instances/match_instances.hpp"

namespace cgpip {

namespace {

// Rejection compares a bound with the bar; the margin absorbs the rounding of two MCCs computed from different
// counts, so that it can only make rejection rarer, never wrong.
constexpr double kRejectionMargin = 1e-9;

}  // namespace

Evaluator::Evaluator(std::span<const Sample> samples, FitnessType type, EvaluatorOptions options)
    : samples_(samples),
      type_(type),
      options_(options),
      cache_(options.cache ? options.cache_bytes : 0),
      memo_(options.memo_entries) {
  if (samples_.empty()) throw std::invalid_argument("evaluator: no images to evaluate on");
  plane_count_ = static_cast<int>(samples_.front().planes.size());
  for (const Sample& s : samples_) {
    check_planes(s.planes, plane_count_);
    const cv::Mat& t = s.target;
    const bool ok = type_ == FitnessType::mcc ? t.type() == CV_8UC1 : (t.type() == CV_32FC1 || t.type() == CV_8UC1);
    if (!ok || t.size() != s.planes.front().size())
      throw std::invalid_argument("evaluator: the target of " + s.name + " does not fit the " +
                                  std::string(to_string(type_)) + " fitness or its image size");
    if (options_.aggregate == MccAggregate::ap50) {
      if (type_ != FitnessType::mcc)
        throw std::invalid_argument("evaluator: the AP50 fitness scores masks, not images");
      if (s.instances.empty() || s.instances.type() != CV_32SC1 || s.instances.size() != t.size())
        throw std::invalid_argument(
            "evaluator: the AP50 fitness needs instance labels (labels16/) for every image, "
            "and " +
            s.name + " has none of its size");
    }
    pixel_count_ += t.total();
    if (type_ == FitnessType::mae) {
      cv::Mat t8;
      t.convertTo(t8, CV_8U);
      targets8_.push_back(t8);
    } else {
      masks_.push_back(counting_mask(t));
    }
  }
  if (type_ == FitnessType::mcc) {
    foreground_after_.assign(samples_.size(), 0);
    background_after_.assign(samples_.size(), 0);
    for (std::size_t s = samples_.size() - 1; s > 0; --s) {
      foreground_after_[s - 1] = foreground_after_[s] + masks_[s].foreground;
      background_after_[s - 1] = background_after_[s] + (samples_[s].target.total() - masks_[s].foreground);
    }
  }
  stats_.function_calls.assign(function_set().size(), 0);
  stats_.function_seconds.assign(function_set().size(), 0.0);
}

cv::Mat Evaluator::image(const Phenotype& program, const Operand& operand, std::uint32_t sample,
                         std::vector<cv::Mat>& memo) {
  if (operand.kind == Operand::Kind::plane) return samples_[sample].planes[static_cast<std::size_t>(operand.index)];
  return compute(program, operand.index, sample, memo);
}

// Top-down, so that an operation found in the cache needs none of its inputs. The depth is at most the number
// of operations, which a valid genome bounds.
cv::Mat Evaluator::compute(const Phenotype& program, int index, std::uint32_t sample, std::vector<cv::Mat>& memo) {
  cv::Mat& slot = memo[static_cast<std::size_t>(index)];
  if (!slot.empty()) return slot;
  const Operation& op = program.ops[static_cast<std::size_t>(index)];
  const bool cacheable = cacheable_[static_cast<std::size_t>(index)];
  if (cacheable) {
    if (cv::Mat hit = cache_.find({op.key, sample}); !hit.empty()) {
      ++stats_.operations_reused;
      return slot = hit;
    }
  }
  // Arity-0 functions only take the frame size from their first argument.
  const cv::Mat in0 = op.inputs.empty() ? samples_[sample].planes[0] : image(program, op.inputs[0], sample, memo);
  const cv::Mat in1 = op.inputs.size() > 1 ? image(program, op.inputs[1], sample, memo) : in0;
  const auto t0 = options_.profile ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  slot = compute_operation(op, in0, in1);
  if (options_.profile) {
    const auto f = static_cast<std::size_t>(op.function);
    ++stats_.function_calls[f];
    stats_.function_seconds[f] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  ++stats_.operations_computed;
  if (cacheable) cache_.insert({op.key, sample}, slot);
  return slot;
}

Evaluation Evaluator::evaluate(const Phenotype& program, double bar) {
  if (program.input_count != plane_count_)
    throw std::invalid_argument("evaluator: the program reads " + std::to_string(program.input_count) +
                                " planes, the images have " + std::to_string(plane_count_));
  if (const Evaluation* kept = memo_.find(program.key);
      kept && (!kept->rejected || (bar != kNoBar && kept->fitness > bar + kRejectionMargin))) {
    ++stats_.evaluations;
    ++stats_.recalled;
    stats_.active_operations += program.ops.size();
    return *kept;
  }
  const Evaluation e = evaluate_images(program, bar);
  memo_.insert(program.key, e);
  return e;
}

Evaluation Evaluator::evaluate_images(const Phenotype& program, double bar) {
  cacheable_.assign(program.ops.size(), false);
  if (options_.cache)
    for (std::size_t i = 0; i < program.ops.size(); ++i)
      cacheable_[i] = estimated_call_us(program.ops[i].function, program.ops[i].params) >= options_.cache_min_us;
  ++stats_.evaluations;
  stats_.active_operations += program.ops.size();
  std::vector<cv::Mat> memo(program.ops.size());
  Evaluation e;
  double error_sum = 0;
  double mcc_sum = 0;                      // per_image: the signed MCCs so far
  double ap_sum = 0, inverted_ap_sum = 0;  // ap50: of the mask's objects, and of its complement's
  const bool per_image = options_.aggregate == MccAggregate::per_image;
  const bool ap50 = options_.aggregate == MccAggregate::ap50;
  const auto n = static_cast<std::uint32_t>(samples_.size());
  for (std::uint32_t s = 0; s < n; ++s) {
    for (cv::Mat& m : memo) m.release();
    const cv::Mat out = image(program, program.output, s, memo);
    double lowest = 0;
    if (type_ == FitnessType::mcc) {
      // The global threshold counts in one pass without making the mask; the other endpoints make it, and so does
      // the AP50 fitness, which needs the objects.
      Confusion c;
      if (ap50 || program.endpoint.kind != EndpointKind::global_threshold) {
        const cv::Mat mask = endpoint_mask(out, program.endpoint, program.threshold, false);
        c = confusion_of_masks(mask, samples_[s].target);
        if (ap50) {
          const auto ap = [&](const cv::Mat& m) {
            return instances::match_instances(instances::label_instances(m, instances::InstanceMethod::components),
                                              samples_[s].instances)
                .ap();
          };
          ap_sum += ap(mask);
          inverted_ap_sum += ap(~mask);
        }
      } else {
        c = out.isContinuous() ? confusion(out, masks_[s], program.threshold)
                               : confusion(out, samples_[s].target, program.threshold);
      }
      e.confusion += c;
      if (per_image) mcc_sum += c.mcc();
      // No bound for AP50: an image still to count can change the polarity, and with it every image's score.
      if (bar != kNoBar && !ap50)
        lowest = per_image ? lowest_per_image_fitness(mcc_sum, n - s - 1, n)
                           : lowest_mcc_fitness(e.confusion, foreground_after_[s], background_after_[s]);
    } else {
      error_sum += absolute_error_sum(out, targets8_[s]);
      lowest = error_sum / static_cast<double>(pixel_count_);
    }
    if (s + 1 < n && bar != kNoBar && lowest > bar + kRejectionMargin) {
      e.rejected = true;
      e.fitness = lowest;
      e.mean_abs_error = error_sum / static_cast<double>(pixel_count_);
      ++stats_.rejected;
      stats_.images_skipped += n - s - 1;
      return e;
    }
  }
  if (type_ == FitnessType::mcc) {
    const double mean = mcc_sum / static_cast<double>(n);
    if (ap50)
      e.fitness = 1.0 - (e.confusion.mcc() < 0 ? inverted_ap_sum : ap_sum) / static_cast<double>(n);
    else
      e.fitness = per_image ? 1.0 - (mean < 0 ? -mean : mean) : mcc_fitness(e.confusion);
  } else {
    e.mean_abs_error = error_sum / static_cast<double>(pixel_count_);
    e.fitness = e.mean_abs_error;
  }
  return e;
}

void add_counters(EvaluatorStats& into, const EvaluatorStats& s) {
  into.evaluations += s.evaluations;
  into.operations_computed += s.operations_computed;
  into.operations_reused += s.operations_reused;
  into.active_operations += s.active_operations;
  into.rejected += s.rejected;
  into.images_skipped += s.images_skipped;
  into.recalled += s.recalled;
}

Scores scores_of(const Evaluation& e, bool inverted) {
  Scores s;
  s.fitness = e.fitness;
  s.mean_abs_error = e.mean_abs_error;
  s.confusion = inverted ? e.confusion.inverted() : e.confusion;
  return s;
}

Scores held_out_scores_of(const Evaluation& e, FitnessType type, bool inverted) {
  Scores s = scores_of(e, inverted);
  if (type == FitnessType::mcc) s.fitness = 1.0 - s.confusion.mcc();
  return s;
}

}  // namespace cgpip
