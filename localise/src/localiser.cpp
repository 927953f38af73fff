#include "cgpip/localise/localiser.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <fstream>
#include <future>
#include <random>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "cgpip/json_input/bounded_json.hpp"

namespace cgpip::localise {

namespace {

constexpr const char* format_name = "cgpip-localiser";
constexpr int format_version = 1;
constexpr const char* axis_names[3] = {"X", "Y", "Z"};

std::string fmt(double x) {
  std::ostringstream o;
  o << x;
  return o.str();
}

void check_limits(const Limits& l, const std::string& name) {
  if (!std::isfinite(l.min) || !std::isfinite(l.max) || !(l.min < l.max))
    throw std::invalid_argument("localiser: limits of " + name + " must be finite with min < max (got " + fmt(l.min) +
                                ".." + fmt(l.max) + ")");
}

// Each axis's net gets its own seed, so training one axis alone, or in another order, gives the same net.
std::uint64_t axis_seed(std::uint64_t seed, int axis) {
  return seed * 0x100000001B3ull + 0x51ED27ull * static_cast<std::uint64_t>(axis + 1);
}

}  // namespace

std::array<Limits, input_count> default_input_limits(int image_width, int image_height) {
  if (image_width < 1 || image_height < 1) throw std::invalid_argument("localiser: image size must be positive");
  const double w = image_width, h = image_height;
  return {{{0, w},
           {0, h},
           {0, w},
           {0, h},  // xL yL xR yR
           {-25, 25},
           {-25, 25},
           {-10, 10},  // neck 0-2
           {-20, 20},
           {-15, 15},
           {0, 5},  // eyes 0-2
           {-20, 20},
           {-20, 20},
           {0, 50}}};  // torso 0-2
}

std::array<Limits, 3> default_output_limits() { return {{{0.1, 0.6}, {-0.7, 0.3}, {-1.2, -0.2}}}; }

Localiser::Localiser(std::array<Limits, input_count> input_limits, std::array<Limits, 3> output_limits,
                     std::array<Mlp, 3> nets, int image_width, int image_height)
    : input_limits_(input_limits),
      output_limits_(output_limits),
      nets_(std::move(nets)),
      image_width_(image_width),
      image_height_(image_height) {
  for (int k = 0; k < input_count; ++k) check_limits(input_limits_[k], std::string(sample_columns[k]));
  for (int a = 0; a < 3; ++a) {
    check_limits(output_limits_[a], axis_names[a]);
    if (nets_[a].inputs() != input_count)
      throw std::invalid_argument(std::string("localiser: the ") + axis_names[a] + " net has " +
                                  std::to_string(nets_[a].inputs()) + " inputs, needs 13");
  }
  if (image_width_ < 1 || image_height_ < 1) throw std::invalid_argument("localiser: image size must be positive");
}

Eigen::VectorXd Localiser::scale_inputs(const std::array<double, 4>& pixels, const std::array<double, 9>& joints,
                                        std::uint32_t* clamped_mask) const {
  Eigen::VectorXd v(input_count);
  std::uint32_t mask = 0;
  for (int k = 0; k < input_count; ++k) {
    const double x = k < 4 ? pixels[k] : joints[k - 4];
    if (!std::isfinite(x))
      throw std::invalid_argument("localiser: input " + std::string(sample_columns[k]) + " is " + fmt(x));
    const Limits& l = input_limits_[k];
    if (x < l.min || x > l.max) mask |= 1u << k;
    v(k) = 2.0 * (std::clamp(x, l.min, l.max) - l.min) / (l.max - l.min) - 1.0;
  }
  if (clamped_mask) *clamped_mask = mask;
  return v;
}

double Localiser::scale_output(int axis, double metres) const {
  const Limits& l = output_limits_.at(axis);
  return 2.0 * (metres - l.min) / (l.max - l.min) - 1.0;
}

double Localiser::unscale_output(int axis, double scaled) const {
  const Limits& l = output_limits_.at(axis);
  return l.min + 0.5 * (scaled + 1.0) * (l.max - l.min);
}

Localiser::Prediction Localiser::predict_checked(const std::array<double, 4>& pixels,
                                                 const std::array<double, 9>& joints) const {
  Prediction p;
  const Eigen::VectorXd v = scale_inputs(pixels, joints, &p.clamped_mask);
  p.clamped = std::popcount(p.clamped_mask);
  for (int a = 0; a < 3; ++a) p.position(a) = unscale_output(a, nets_[a].predict(v));
  return p;
}

LocaliserErrors Localiser::evaluate(const std::vector<Sample>& samples) const {
  LocaliserErrors e;
  e.samples = samples.size();
  if (samples.empty()) return e;
  std::array<double, 3> sum_abs{}, sum_sq{};
  double sum_euclid = 0;
  for (const Sample& s : samples) {
    const Prediction p = predict_checked(s.pixels, s.joints);
    e.clamped_inputs += static_cast<std::size_t>(p.clamped);
    const Eigen::Vector3d d = (p.position - s.position) * 1000.0;
    for (int a = 0; a < 3; ++a) {
      sum_abs[a] += std::abs(d(a));
      sum_sq[a] += d(a) * d(a);
      e.axes[a].max_mm = std::max(e.axes[a].max_mm, std::abs(d(a)));
    }
    sum_euclid += d.norm();
  }
  const double n = static_cast<double>(samples.size());
  for (int a = 0; a < 3; ++a) {
    e.axes[a].mae_mm = sum_abs[a] / n;
    e.axes[a].rms_mm = std::sqrt(sum_sq[a] / n);
  }
  e.mean_euclidean_mm = sum_euclid / n;
  return e;
}

Localiser Localiser::train(const std::vector<Sample>& samples, const LocaliserSettings& settings,
                           LocaliserReport* report_out) {
  LocaliserReport report;
  report.samples = samples.size();
  if (!(settings.test_fraction >= 0 && settings.test_fraction < 1))
    throw std::invalid_argument("localiser: test fraction must be in [0, 1)");
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    bool finite = s.position.allFinite();
    for (const double x : s.pixels) finite = finite && std::isfinite(x);
    for (const double x : s.joints) finite = finite && std::isfinite(x);
    if (!finite) throw std::invalid_argument("localiser: sample " + std::to_string(i + 1) + " holds NaN or Inf");
  }

  std::mt19937_64 rng(settings.seed);
  std::vector<std::size_t> order(samples.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  seeded_shuffle(order, rng);
  const auto n_test = static_cast<std::size_t>(std::lround(settings.test_fraction * double(samples.size())));
  // Ten is far too few to localise anything well; below it the split and the error figures mean nothing at all.
  if (samples.size() < 10)
    throw std::invalid_argument("localiser: " + std::to_string(samples.size()) +
                                " samples are too few to train on (need at least 10)");
  std::vector<Sample> train_set, test_set;
  for (std::size_t k = 0; k < order.size(); ++k) (k < n_test ? test_set : train_set).push_back(samples[order[k]]);
  report.train_count = train_set.size();
  report.test_count = test_set.size();

  Localiser model;
  model.image_width_ = settings.image_width;
  model.image_height_ = settings.image_height;
  model.input_limits_ = default_input_limits(settings.image_width, settings.image_height);
  for (int k = 0; k < 9; ++k) model.input_limits_[4 + k] = settings.joint_limits[k];
  for (int k = 0; k < input_count; ++k) check_limits(model.input_limits_[k], std::string(sample_columns[k]));

  // Only the training part decides the output limits: the test part must stay unseen.
  model.output_limits_ = settings.output_limits;
  for (int a = 0; a < 3; ++a) {
    Limits& l = model.output_limits_[a];
    check_limits(l, axis_names[a]);
    double lo = train_set.front().position(a), hi = lo;
    for (const Sample& s : train_set) {
      lo = std::min(lo, s.position(a));
      hi = std::max(hi, s.position(a));
    }
    if (settings.output_limits_from_data) {
      const double margin = settings.output_margin * std::max(hi - lo, 1e-3);
      l = {lo - margin, hi + margin};
      continue;
    }
    const double margin = settings.output_margin * (l.max - l.min);
    const Limits before = l;
    if (lo < l.min) l.min = lo - margin;
    if (hi > l.max) l.max = hi + margin;
    if (!(l == before))
      report.warnings.push_back(std::string(axis_names[a]) + ": training positions span " + fmt(lo) + ".." + fmt(hi) +
                                " m, outside the limits " + fmt(before.min) + ".." + fmt(before.max) + "; widened to " +
                                fmt(l.min) + ".." + fmt(l.max));
  }

  Eigen::MatrixXd x_train(input_count, static_cast<Eigen::Index>(train_set.size()));
  std::array<Eigen::VectorXd, 3> t_train;
  for (auto& t : t_train) t.resize(static_cast<Eigen::Index>(train_set.size()));
  std::array<double, 4> pixel_max{};
  for (std::size_t i = 0; i < samples.size(); ++i) {
    std::uint32_t mask = 0;
    model.scale_inputs(samples[i].pixels, samples[i].joints, &mask);
    for (int k = 0; k < input_count; ++k) report.clamped_per_input[k] += (mask >> k) & 1u;
    for (int k = 0; k < 4; ++k) pixel_max[k] = std::max(pixel_max[k], samples[i].pixels[k]);
  }
  for (std::size_t i = 0; i < train_set.size(); ++i) {
    const auto col = static_cast<Eigen::Index>(i);
    x_train.col(col) = model.scale_inputs(train_set[i].pixels, train_set[i].joints);
    for (int a = 0; a < 3; ++a) t_train[a](col) = model.scale_output(a, train_set[i].position(a));
  }
  for (int k = 0; k < input_count; ++k) {
    if (report.clamped_per_input[k] == 0) continue;
    const Limits& l = model.input_limits_[k];
    report.warnings.push_back(std::string(sample_columns[k]) + ": " + std::to_string(report.clamped_per_input[k]) +
                              " values outside " + fmt(l.min) + ".." + fmt(l.max) + " were clamped" +
                              (k < 4 ? " (is the image size right?)" : ""));
  }
  // Pixels that never reach half the image suggest the samples come from smaller images than the limits assume,
  // which wastes half the input range (e.g. 320x240 cameras against the 640x480 default).
  if (samples.size() >= 20 && std::max(pixel_max[0], pixel_max[2]) < 0.5 * settings.image_width &&
      std::max(pixel_max[1], pixel_max[3]) < 0.5 * settings.image_height)
    report.warnings.push_back("pixel positions stay below half of " + std::to_string(settings.image_width) + "x" +
                              std::to_string(settings.image_height) + ": is the image size right?");

  auto train_axis = [&](int a) {
    MlpSettings ms = settings.mlp;
    ms.seed = axis_seed(settings.seed, a);
    Mlp net(input_count, ms.hidden, ms.seed);
    MlpTrainReport r = net.train(x_train, t_train[a], ms);
    return std::pair{std::move(net), std::move(r)};
  };
  if (settings.parallel) {
    std::array<std::future<std::pair<Mlp, MlpTrainReport>>, 3> jobs;
    for (int a = 0; a < 3; ++a) jobs[a] = std::async(std::launch::async, train_axis, a);
    for (int a = 0; a < 3; ++a) std::tie(model.nets_[a], report.training[a]) = jobs[a].get();
  } else {
    for (int a = 0; a < 3; ++a) std::tie(model.nets_[a], report.training[a]) = train_axis(a);
  }

  report.train = model.evaluate(train_set);
  report.test = model.evaluate(test_set);

  nlohmann::json info = {{"seed", settings.seed},
                         {"samples", report.samples},
                         {"train_samples", report.train_count},
                         {"test_samples", report.test_count},
                         {"hidden", settings.mlp.hidden},
                         {"learning_rate", settings.mlp.learning_rate},
                         {"momentum", settings.mlp.momentum},
                         {"max_epochs", settings.mlp.max_epochs},
                         {"warnings", report.warnings}};
  for (int a = 0; a < 3; ++a) {
    info["axes"][axis_names[a]] = {
        {"epochs", report.training[a].epochs},       {"best_epoch", report.training[a].best_epoch},
        {"converged", report.training[a].converged}, {"train_mae_mm", report.train.axes[a].mae_mm},
        {"test_mae_mm", report.test.axes[a].mae_mm}, {"test_rms_mm", report.test.axes[a].rms_mm},
        {"test_max_mm", report.test.axes[a].max_mm}};
  }
  info["test_mean_euclidean_mm"] = report.test.mean_euclidean_mm;
  model.training_info_ = std::move(info);
  if (report_out) *report_out = std::move(report);
  return model;
}

nlohmann::json Localiser::to_json() const {
  nlohmann::json inputs = nlohmann::json::array(), outputs = nlohmann::json::array();
  for (int k = 0; k < input_count; ++k)
    inputs.push_back({{"name", sample_columns[k]}, {"min", input_limits_[k].min}, {"max", input_limits_[k].max}});
  for (int a = 0; a < 3; ++a)
    outputs.push_back({{"name", axis_names[a]},
                       {"min", output_limits_[a].min},
                       {"max", output_limits_[a].max},
                       {"network", localise::to_json(nets_[a])}});
  return {{"format", format_name},
          {"version", format_version},
          {"image_size", {image_width_, image_height_}},
          {"units", "pixels, degrees; outputs in metres"},
          // Says how to read the nets without this code: scale each input to [-1, 1] by its limits (clamped),
          // y = net output in (0, 1), s = 2y - 1, position = min + (s + 1) / 2 (max - min).
          {"output_mapping", "sigmoid y in (0,1); scaled s = 2y-1 in [-1,1]; metres = min + (s+1)/2*(max-min)"},
          {"inputs", std::move(inputs)},
          {"outputs", std::move(outputs)},
          {"training", training_info_}};
}

Localiser Localiser::from_json(const nlohmann::json& j) {
  auto need = [](const nlohmann::json& o, const char* key, const std::string& where) -> const nlohmann::json& {
    if (!o.is_object() || !o.contains(key))
      throw std::runtime_error("localiser model: missing '" + std::string(key) + "' in " + where);
    return o.at(key);
  };
  auto limits = [&](const nlohmann::json& o, const std::string& where) {
    const auto& lo = need(o, "min", where);
    const auto& hi = need(o, "max", where);
    if (!lo.is_number() || !hi.is_number())
      throw std::runtime_error("localiser model: limits of " + where + " must be numbers");
    return Limits{lo.get<double>(), hi.get<double>()};
  };
  if (!j.is_object() || j.value("format", "") != format_name)
    throw std::runtime_error(std::string("localiser model: not a '") + format_name + "' file");
  if (j.value("version", 0) != format_version)
    throw std::runtime_error("localiser model: version " + shown(need(j, "version", "the model")) +
                             " is not supported (this build reads version " + std::to_string(format_version) + ")");
  const auto& size = need(j, "image_size", "the model");
  if (!size.is_array() || size.size() != 2 || !size[0].is_number_integer() || !size[1].is_number_integer())
    throw std::runtime_error("localiser model: 'image_size' must be [width, height]");
  const auto& ins = need(j, "inputs", "the model");
  const auto& outs = need(j, "outputs", "the model");
  if (!ins.is_array() || ins.size() != input_count)
    throw std::runtime_error("localiser model: 'inputs' must list the 13 inputs");
  if (!outs.is_array() || outs.size() != 3) throw std::runtime_error("localiser model: 'outputs' must list X, Y, Z");
  std::array<Limits, input_count> in_limits;
  for (int k = 0; k < input_count; ++k) {
    const std::string name(sample_columns[k]);
    // The order carries the meaning, so a file that lists other inputs (or the same in another order) is refused.
    if (need(ins[k], "name", "inputs[" + std::to_string(k) + "]") != name)
      throw std::runtime_error("localiser model: inputs[" + std::to_string(k) + "] must be " + name);
    in_limits[k] = limits(ins[k], name);
  }
  std::array<Limits, 3> out_limits;
  std::array<Mlp, 3> nets;
  for (int a = 0; a < 3; ++a) {
    if (need(outs[a], "name", "outputs[" + std::to_string(a) + "]") != axis_names[a])
      throw std::runtime_error(std::string("localiser model: outputs[") + std::to_string(a) + "] must be " +
                               axis_names[a]);
    out_limits[a] = limits(outs[a], axis_names[a]);
    try {
      nets[a] = mlp_from_json(need(outs[a], "network", axis_names[a]));
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string("localiser model: ") + axis_names[a] + ": " + e.what());
    }
  }
  Localiser model(in_limits, out_limits, std::move(nets), size[0].get<int>(), size[1].get<int>());
  if (j.contains("training")) model.training_info_ = j.at("training");
  return model;
}

void Localiser::save(const std::filesystem::path& file) const {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw std::runtime_error(file.string() + ": cannot write the model");
  out << to_json().dump(2) << '\n';
  out.flush();
  if (!out) throw std::runtime_error(file.string() + ": write failed");
}

Localiser Localiser::load(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the model");
  nlohmann::json j;
  try {
    j = parse_bounded_json(in);
  } catch (const JsonInputError& e) {
    throw std::runtime_error(file.string() + ": not JSON: " + e.what());
  }
  try {
    return from_json(j);
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
}

}  // namespace cgpip::localise
