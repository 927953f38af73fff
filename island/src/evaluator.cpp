#include "cgpip/island/evaluator.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

#include "cgpip/functions/function_set.hpp"
#include "cgpip/genome/interpreter.hpp"

namespace cgpip {

Evaluator::Evaluator(std::span<const Sample> samples, FitnessType type, EvaluatorOptions options)
    : samples_(samples), type_(type), options_(options), cache_(options.cache ? options.cache_bytes : 0) {
  if (samples_.empty()) throw std::invalid_argument("evaluator: no images to evaluate on");
  plane_count_ = static_cast<int>(samples_.front().planes.size());
  for (const Sample& s : samples_) {
    check_planes(s.planes, plane_count_);
    const cv::Mat& t = s.target;
    const bool ok = type_ == FitnessType::mcc ? t.type() == CV_8UC1 : (t.type() == CV_32FC1 || t.type() == CV_8UC1);
    if (!ok || t.size() != s.planes.front().size())
      throw std::invalid_argument("evaluator: the target of " + s.name + " does not fit the " +
                                  std::string(to_string(type_)) + " fitness or its image size");
    pixel_count_ += t.total();
    if (type_ == FitnessType::mae) {
      cv::Mat t8;
      t.convertTo(t8, CV_8U);
      targets8_.push_back(t8);
    }
  }
  stats_.function_calls.assign(function_set().size(), 0);
  stats_.function_seconds.assign(function_set().size(), 0.0);
  for (int k = 0; k < plane_count_; ++k) {
    auto set = std::make_shared<ImageSet>();
    for (const Sample& s : samples_) set->push_back(s.planes[static_cast<std::size_t>(k)]);
    planes_.push_back(std::move(set));
  }
}

SharedImageSet Evaluator::image_set(const Phenotype& program, const Operand& operand,
                                    std::vector<SharedImageSet>& memo) {
  if (operand.kind == Operand::Kind::plane) return planes_[static_cast<std::size_t>(operand.index)];
  return compute(program, operand.index, memo);
}

// Top-down, so that an operation found in the cache needs none of its inputs.
SharedImageSet Evaluator::compute(const Phenotype& program, int index, std::vector<SharedImageSet>& memo) {
  SharedImageSet& slot = memo[static_cast<std::size_t>(index)];
  if (slot) return slot;
  const Operation& op = program.ops[static_cast<std::size_t>(index)];
  if (options_.cache) {
    if (SharedImageSet hit = cache_.find(op.key)) {
      ++stats_.operations_reused;
      return slot = std::move(hit);
    }
  }
  // Arity-0 functions only take the frame size from their first argument.
  const SharedImageSet in0 = op.inputs.empty() ? planes_[0] : image_set(program, op.inputs[0], memo);
  const SharedImageSet in1 = op.inputs.size() > 1 ? image_set(program, op.inputs[1], memo) : in0;
  auto out = std::make_shared<ImageSet>();
  out->reserve(samples_.size());
  const auto t0 = options_.profile ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  for (std::size_t s = 0; s < samples_.size(); ++s) out->push_back(compute_operation(op, (*in0)[s], (*in1)[s]));
  if (options_.profile) {
    const auto f = static_cast<std::size_t>(op.function);
    stats_.function_calls[f] += samples_.size();
    stats_.function_seconds[f] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  ++stats_.operations_computed;
  if (options_.cache) cache_.insert(op.key, out);
  return slot = std::move(out);
}

SharedImageSet Evaluator::outputs(const Phenotype& program) {
  if (program.input_count != plane_count_)
    throw std::invalid_argument("evaluator: the program reads " + std::to_string(program.input_count) +
                                " planes, the images have " + std::to_string(plane_count_));
  std::vector<SharedImageSet> memo(program.ops.size());
  return image_set(program, program.output, memo);
}

Evaluation Evaluator::evaluate(const Phenotype& program) {
  const SharedImageSet out = outputs(program);
  ++stats_.evaluations;
  stats_.active_operations += program.ops.size();
  Evaluation e;
  if (type_ == FitnessType::mcc) {
    // The global threshold counts in one pass without making the mask; the other endpoints make it.
    for (std::size_t s = 0; s < samples_.size(); ++s)
      e.confusion += program.endpoint.kind == EndpointKind::global_threshold
                         ? confusion((*out)[s], samples_[s].target, program.threshold)
                         : confusion_of_masks(endpoint_mask((*out)[s], program.endpoint, program.threshold, false),
                                              samples_[s].target);
    e.fitness = mcc_fitness(e.confusion);
  } else {
    double sum = 0;
    for (std::size_t s = 0; s < samples_.size(); ++s) sum += absolute_error_sum((*out)[s], targets8_[s]);
    e.mean_abs_error = sum / static_cast<double>(pixel_count_);
    e.fitness = e.mean_abs_error;
  }
  return e;
}

void add_counters(EvaluatorStats& into, const EvaluatorStats& s) {
  into.evaluations += s.evaluations;
  into.operations_computed += s.operations_computed;
  into.operations_reused += s.operations_reused;
  into.active_operations += s.active_operations;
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
