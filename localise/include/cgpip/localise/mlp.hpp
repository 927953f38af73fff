#pragma once
// The feed-forward network of thesis section 3.5 (figure 3.29, eqs. 3.13-3.14): N inputs, one hidden layer of
// sigmoid units with a bias, one sigmoid output with a bias, trained by standard error back-propagation with
// momentum, one online update per sample.
//
// Output mapping. The sigmoid output y lies in (0, 1) but the scaled quantities of table 3.4 lie in [-1, 1]. The
// network is trained on y against (t + 1) / 2 and reports s = 2y - 1. Mapping the target, rather than changing the
// activation to tanh, keeps the net exactly the one eq. 3.14 describes, so the thesis' learning rate 0.35 and
// momentum 0.1 act on the gradients they were tuned for. The error that is back-propagated is E = 1/2 (y - y*)^2
// in the (0, 1) space for the same reason.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

namespace cgpip::localise {

struct MlpSettings {
  int hidden = 10;              // thesis figure 3.33: ten gave the lowest error (for whoever builds the net)
  double learning_rate = 0.35;  // thesis section 3.6.3
  double momentum = 0.1;
  int max_epochs = 5000;  // the thesis converged after ~1700-1800 epochs; this is only a backstop
  // Converged when the best training error has improved by less than `convergence_tolerance` (relative) over the
  // last `convergence_window` epochs. Online updates make the error jitter from epoch to epoch, so one epoch's
  // change says little; a window does. A window of 0 disables early stopping.
  int convergence_window = 200;
  double convergence_tolerance = 0.01;
  std::uint64_t seed = 1;  // weight initialisation and the order of samples in each epoch
};

struct MlpTrainReport {
  int epochs = 0;                   // epochs run
  int best_epoch = 0;               // the epoch whose weights were kept (1-based)
  bool converged = false;           // stopped by the convergence rule rather than by max_epochs
  std::vector<double> train_error;  // per epoch: mean of E = 1/2 (y - y*)^2 over the training set, after the epoch
};

// The derivatives of E for one sample, shaped like the parameters.
struct MlpGradient {
  Eigen::MatrixXd w_hidden;  // hidden x inputs
  Eigen::VectorXd b_hidden;  // hidden
  Eigen::VectorXd w_out;     // hidden
  double b_out = 0;
};

class Mlp {
 public:
  Mlp() = default;
  // Weights drawn uniformly from [-0.5, 0.5] (Fausett's suggestion for sigmoid back-propagation nets).
  Mlp(int inputs, int hidden, std::uint64_t seed);

  int inputs() const { return static_cast<int>(w_hidden_.cols()); }
  int hidden() const { return static_cast<int>(w_hidden_.rows()); }

  // The raw sigmoid output y in (0, 1).
  double output(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  // The scaled prediction s = 2y - 1 in (-1, 1).
  double predict(const Eigen::Ref<const Eigen::VectorXd>& x) const { return 2.0 * output(x) - 1.0; }

  // E = 1/2 (y - (t + 1) / 2)^2 for a scaled target t in [-1, 1], and its gradient.
  double error(const Eigen::Ref<const Eigen::VectorXd>& x, double t) const;
  MlpGradient gradient(const Eigen::Ref<const Eigen::VectorXd>& x, double t) const;

  // Trains from the current weights. `inputs` holds one sample per column, `targets` the scaled targets in
  // [-1, 1]. The weights kept are those of the epoch with the lowest training error: the last epoch's are only one
  // noisy draw around it. `on_epoch` (optional) sees the net after each epoch, e.g. to watch a held-out error.
  MlpTrainReport train(const Eigen::MatrixXd& inputs, const Eigen::VectorXd& targets, const MlpSettings& settings,
                       const std::function<void(int epoch, const Mlp&)>& on_epoch = {});

  // Mean E over a data set, in the (0, 1) output space.
  double mean_error(const Eigen::MatrixXd& inputs, const Eigen::VectorXd& targets) const;

  const Eigen::MatrixXd& w_hidden() const { return w_hidden_; }
  const Eigen::VectorXd& b_hidden() const { return b_hidden_; }
  const Eigen::VectorXd& w_out() const { return w_out_; }
  double b_out() const { return b_out_; }
  // For tests and loading; shapes must agree with each other.
  void set_weights(Eigen::MatrixXd w_hidden, Eigen::VectorXd b_hidden, Eigen::VectorXd w_out, double b_out);

  friend bool operator==(const Mlp& a, const Mlp& b) {
    return a.w_hidden_ == b.w_hidden_ && a.b_hidden_ == b.b_hidden_ && a.w_out_ == b.w_out_ && a.b_out_ == b.b_out_;
  }

 private:
  Eigen::MatrixXd w_hidden_;
  Eigen::VectorXd b_hidden_;
  Eigen::VectorXd w_out_;
  double b_out_ = 0;
};

// Fisher-Yates on raw std::mt19937_64 draws. std::shuffle and std::uniform_*_distribution differ between
// standard libraries, the engine does not, so a seed gives the same split and the same model everywhere.
void seeded_shuffle(std::vector<std::size_t>& order, std::mt19937_64& rng);
double uniform01(std::mt19937_64& rng);  // [0, 1), 53 random bits

// {"inputs": N, "hidden": H, "w_hidden": [[...] x H], "b_hidden": [...], "w_out": [...], "b_out": b}.
// Doubles are written in their shortest round-trip form, so a loaded net predicts bit for bit the same.
nlohmann::json to_json(const Mlp& net);
Mlp mlp_from_json(const nlohmann::json& j);  // throws std::runtime_error naming the bad field

}  // namespace cgpip::localise
