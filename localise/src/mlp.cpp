#include "cgpip/localise/mlp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

namespace cgpip::localise {

namespace {

double sigmoid(double u) { return 1.0 / (1.0 + std::exp(-u)); }

// Weight initialisation and sample order draw from separate streams, so that changing the number of epochs (or
// how the order is drawn) never changes the initial weights of a seed.
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);  // splitmix64
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

void check_shapes(const Eigen::MatrixXd& w_hidden, const Eigen::VectorXd& b_hidden, const Eigen::VectorXd& w_out) {
  if (w_hidden.rows() < 1 || w_hidden.cols() < 1 || b_hidden.size() != w_hidden.rows() ||
      w_out.size() != w_hidden.rows())
    throw std::invalid_argument("mlp: weight shapes disagree (w_hidden " + std::to_string(w_hidden.rows()) + "x" +
                                std::to_string(w_hidden.cols()) + ", b_hidden " + std::to_string(b_hidden.size()) +
                                ", w_out " + std::to_string(w_out.size()) + ")");
}

}  // namespace

void seeded_shuffle(std::vector<std::size_t>& order, std::mt19937_64& rng) {
  // `rng() % k` is biased by at most k / 2^64, far below anything a training order could notice.
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng() % i]);
}

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

Mlp::Mlp(int inputs, int hidden, std::uint64_t seed) {
  if (inputs < 1 || hidden < 1) throw std::invalid_argument("mlp: needs at least one input and one hidden unit");
  std::mt19937_64 rng(stream_seed(seed, 0));
  auto draw = [&] { return uniform01(rng) - 0.5; };
  w_hidden_.resize(hidden, inputs);
  b_hidden_.resize(hidden);
  w_out_.resize(hidden);
  // Drawn in a fixed order, element by element, so the weights do not depend on Eigen's storage order.
  for (int h = 0; h < hidden; ++h) {
    for (int i = 0; i < inputs; ++i) w_hidden_(h, i) = draw();
    b_hidden_(h) = draw();
  }
  for (int h = 0; h < hidden; ++h) w_out_(h) = draw();
  b_out_ = draw();
}

void Mlp::set_weights(Eigen::MatrixXd w_hidden, Eigen::VectorXd b_hidden, Eigen::VectorXd w_out, double b_out) {
  check_shapes(w_hidden, b_hidden, w_out);
  w_hidden_ = std::move(w_hidden);
  b_hidden_ = std::move(b_hidden);
  w_out_ = std::move(w_out);
  b_out_ = b_out;
}

double Mlp::output(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (x.size() != inputs())
    throw std::invalid_argument("mlp: " + std::to_string(x.size()) + " inputs given, the net has " +
                                std::to_string(inputs()));
  const Eigen::VectorXd h = (w_hidden_ * x + b_hidden_).unaryExpr(&sigmoid);
  return sigmoid(w_out_.dot(h) + b_out_);
}

double Mlp::error(const Eigen::Ref<const Eigen::VectorXd>& x, double t) const {
  const double d = output(x) - 0.5 * (t + 1.0);
  return 0.5 * d * d;
}

MlpGradient Mlp::gradient(const Eigen::Ref<const Eigen::VectorXd>& x, double t) const {
  if (x.size() != inputs()) throw std::invalid_argument("mlp: wrong number of inputs for gradient");
  const Eigen::VectorXd h = (w_hidden_ * x + b_hidden_).unaryExpr(&sigmoid);
  const double y = sigmoid(w_out_.dot(h) + b_out_);
  const double delta_out = (y - 0.5 * (t + 1.0)) * y * (1.0 - y);
  const Eigen::VectorXd delta_hidden = (delta_out * w_out_.array() * h.array() * (1.0 - h.array())).matrix();
  MlpGradient g;
  g.w_hidden = delta_hidden * x.transpose();
  g.b_hidden = delta_hidden;
  g.w_out = delta_out * h;
  g.b_out = delta_out;
  return g;
}

double Mlp::mean_error(const Eigen::MatrixXd& inputs, const Eigen::VectorXd& targets) const {
  if (inputs.cols() == 0) return 0;
  const Eigen::MatrixXd h = ((w_hidden_ * inputs).colwise() + b_hidden_).unaryExpr(&sigmoid);
  const Eigen::ArrayXd y = ((h.transpose() * w_out_).array() + b_out_).unaryExpr(&sigmoid);
  const Eigen::ArrayXd d = y - 0.5 * (targets.array() + 1.0);
  return 0.5 * d.square().mean();
}

MlpTrainReport Mlp::train(const Eigen::MatrixXd& inputs, const Eigen::VectorXd& targets, const MlpSettings& s,
                          const std::function<void(int, const Mlp&)>& on_epoch) {
  if (w_hidden_.size() == 0) throw std::logic_error("mlp: train() on a net without weights");
  if (inputs.rows() != this->inputs())
    throw std::invalid_argument("mlp: samples have " + std::to_string(inputs.rows()) + " inputs, the net " +
                                std::to_string(this->inputs()));
  if (inputs.cols() != targets.size() || inputs.cols() == 0)
    throw std::invalid_argument("mlp: needs one target per sample and at least one sample");
  if (!inputs.allFinite() || !targets.allFinite()) throw std::invalid_argument("mlp: samples must be finite");
  if (!(s.learning_rate > 0) || !(s.momentum >= 0 && s.momentum < 1) || s.max_epochs < 1 || s.convergence_window < 0 ||
      !(s.convergence_tolerance >= 0))
    throw std::invalid_argument("mlp: learning rate > 0, momentum in [0, 1), max_epochs >= 1 required");

  const Eigen::Index n = inputs.cols();
  const int hidden = this->hidden();
  const Eigen::VectorXd y_target = 0.5 * (targets.array() + 1.0);
  const double eta = s.learning_rate, alpha = s.momentum;

  // Classic momentum: dw(t) = -eta dE/dw + alpha dw(t-1), applied after every sample.
  Eigen::MatrixXd v_w_hidden = Eigen::MatrixXd::Zero(hidden, this->inputs());
  Eigen::VectorXd v_b_hidden = Eigen::VectorXd::Zero(hidden), v_w_out = Eigen::VectorXd::Zero(hidden);
  double v_b_out = 0;
  Eigen::VectorXd h(hidden), delta_hidden(hidden);  // reused: no allocation per sample

  std::mt19937_64 rng(stream_seed(s.seed, 1));
  std::vector<std::size_t> order(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;

  MlpTrainReport report;
  Mlp best = *this;
  double best_error = std::numeric_limits<double>::infinity();
  std::vector<double> best_so_far;  // best training error after each epoch, for the convergence window
  for (int epoch = 1; epoch <= s.max_epochs; ++epoch) {
    seeded_shuffle(order, rng);
    for (const std::size_t i : order) {
      const auto x = inputs.col(static_cast<Eigen::Index>(i));
      h.noalias() = w_hidden_ * x;
      h = (h + b_hidden_).unaryExpr(&sigmoid);
      const double y = sigmoid(w_out_.dot(h) + b_out_);
      const double delta_out = (y - y_target(static_cast<Eigen::Index>(i))) * y * (1.0 - y);
      // From the output weights as they were before this sample's update, as back-propagation requires.
      delta_hidden = (delta_out * w_out_.array() * h.array() * (1.0 - h.array())).matrix();
      v_w_hidden *= alpha;
      v_w_hidden.noalias() -= eta * delta_hidden * x.transpose();
      w_hidden_ += v_w_hidden;
      v_b_hidden = alpha * v_b_hidden - eta * delta_hidden;
      b_hidden_ += v_b_hidden;
      v_w_out = alpha * v_w_out - (eta * delta_out) * h;
      w_out_ += v_w_out;
      v_b_out = alpha * v_b_out - eta * delta_out;
      b_out_ += v_b_out;
    }
    const double err = mean_error(inputs, targets);
    report.train_error.push_back(err);
    report.epochs = epoch;
    if (err < best_error) {
      best_error = err;
      best = *this;
      report.best_epoch = epoch;
    }
    best_so_far.push_back(best_error);
    if (on_epoch) on_epoch(epoch, *this);
    if (s.convergence_window > 0 && epoch > s.convergence_window) {
      const double then = best_so_far[static_cast<std::size_t>(epoch - 1 - s.convergence_window)];
      if (then - best_error <= s.convergence_tolerance * then) {
        report.converged = true;
        break;
      }
    }
  }
  if (report.best_epoch > 0) *this = std::move(best);
  return report;
}

nlohmann::json to_json(const Mlp& net) {
  nlohmann::json w = nlohmann::json::array();
  for (int h = 0; h < net.hidden(); ++h) {
    nlohmann::json row = nlohmann::json::array();
    for (int i = 0; i < net.inputs(); ++i) row.push_back(net.w_hidden()(h, i));
    w.push_back(std::move(row));
  }
  return {{"inputs", net.inputs()},
          {"hidden", net.hidden()},
          {"w_hidden", std::move(w)},
          {"b_hidden", std::vector<double>(net.b_hidden().begin(), net.b_hidden().end())},
          {"w_out", std::vector<double>(net.w_out().begin(), net.w_out().end())},
          {"b_out", net.b_out()}};
}

Mlp mlp_from_json(const nlohmann::json& j) {
  auto field = [&](const char* name) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(name)) throw std::runtime_error(std::string("mlp: missing field '") + name + "'");
    return j.at(name);
  };
  auto numbers = [](const nlohmann::json& a, std::size_t expected, const std::string& name) {
    if (!a.is_array() || a.size() != expected)
      throw std::runtime_error("mlp: '" + name + "' must be an array of " + std::to_string(expected) + " numbers");
    Eigen::VectorXd v(static_cast<Eigen::Index>(expected));
    for (std::size_t k = 0; k < expected; ++k) {
      if (!a[k].is_number() || !std::isfinite(a[k].get<double>()))
        throw std::runtime_error("mlp: '" + name + "'[" + std::to_string(k) + "] is not a finite number");
      v(static_cast<Eigen::Index>(k)) = a[k].get<double>();
    }
    return v;
  };
  const nlohmann::json& ni = field("inputs");
  const nlohmann::json& nh = field("hidden");
  if (!ni.is_number_integer() || !nh.is_number_integer() || ni.get<int>() < 1 || nh.get<int>() < 1)
    throw std::runtime_error("mlp: 'inputs' and 'hidden' must be positive integers");
  const auto inputs = ni.get<std::size_t>(), hidden = nh.get<std::size_t>();
  const nlohmann::json& rows = field("w_hidden");
  if (!rows.is_array() || rows.size() != hidden)
    throw std::runtime_error("mlp: 'w_hidden' must have " + std::to_string(hidden) + " rows");
  Eigen::MatrixXd w(static_cast<Eigen::Index>(hidden), static_cast<Eigen::Index>(inputs));
  for (std::size_t h = 0; h < hidden; ++h)
    w.row(static_cast<Eigen::Index>(h)) = numbers(rows[h], inputs, "w_hidden[" + std::to_string(h) + "]").transpose();
  const nlohmann::json& bo = field("b_out");
  if (!bo.is_number() || !std::isfinite(bo.get<double>())) throw std::runtime_error("mlp: 'b_out' is not a number");
  Mlp net;
  net.set_weights(std::move(w), numbers(field("b_hidden"), hidden, "b_hidden"),
                  numbers(field("w_out"), hidden, "w_out"), bo.get<double>());
  return net;
}

}  // namespace cgpip::localise
