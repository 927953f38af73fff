#pragma once
// The learned 3D localiser of thesis section 3.5: one MLP per Cartesian axis, each fed the 13-vector
// v = (xL, yL, xR, yR, neck0-2, eye0-2, torso0-2) scaled to [-1, 1] by the limits of table 3.3, and predicting its
// axis scaled by the limits of table 3.4. There is no kinematic model and no calibration: what the nets know of the
// cameras and the body comes from the samples.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "cgpip/localise/mlp.hpp"
#include "cgpip/localise/samples.hpp"

namespace cgpip::localise {

inline constexpr int input_count = 13;

struct Limits {
  double min = 0, max = 1;
  friend bool operator==(const Limits&, const Limits&) = default;
};

// Table 3.3: the image size for the pixels (the thesis' 640x480 cameras by default), the range of motion for the
// joints (neck 0-2, eyes 0-2, torso 0-2, degrees).
std::array<Limits, input_count> default_input_limits(int image_width = 640, int image_height = 480);
// Table 3.4: X 0.1..0.6, Y -0.7..0.3, Z -1.2..-0.2 (metres).
std::array<Limits, 3> default_output_limits();

struct LocaliserSettings {
  int image_width = 640, image_height = 480;  // the pixel limits; the joint limits below are table 3.3's
  std::array<Limits, 9> joint_limits = [] {
    std::array<Limits, 9> j;
    const auto all = default_input_limits();
    for (int k = 0; k < 9; ++k) j[k] = all[4 + k];
    return j;
  }();
  // Where the training positions leave these limits, the limits are widened to the data's range plus
  // `output_margin` times the original span on that side: the sigmoid reaches 0 and 1 only asymptotically, so a
  // sample scaled to exactly +-1 would pull the weights up without bound.
  std::array<Limits, 3> output_limits = default_output_limits();
  // Table 3.4's limits are in the frame of the thesis' robot; in another frame (the simulator's) they
  // waste most of the sigmoid's range, so the training positions' own range (plus the margin) can be used.
  bool output_limits_from_data = false;
  double output_margin = 0.05;
  double test_fraction = 0.2;  // the thesis' 80/20 split
  std::uint64_t seed = 1;      // the split and all three nets (mlp.seed is ignored: each axis derives its own)
  MlpSettings mlp;
  bool parallel = true;  // the axes are independent (as the thesis notes), so they train on three threads
};

struct AxisError {
  double mae_mm = 0;  // mean absolute error: what the thesis' tables report
  double rms_mm = 0;
  double max_mm = 0;
};

struct LocaliserErrors {
  std::array<AxisError, 3> axes;
  double mean_euclidean_mm = 0;
  std::size_t samples = 0;
  std::size_t clamped_inputs = 0;  // input values that were outside the limits
};

struct LocaliserReport {
  std::size_t samples = 0, train_count = 0, test_count = 0;
  std::array<MlpTrainReport, 3> training;
  LocaliserErrors train, test;
  std::array<std::size_t, input_count> clamped_per_input{};  // over all samples
  std::vector<std::string> warnings;                         // for the user: clamped inputs, widened limits, ...
};

class Localiser {
 public:
  // Splits the samples (seeded), widens the output limits to the training positions if needed, trains the three
  // nets and measures them on the held-out part. Throws std::invalid_argument for too few or non-finite samples.
  static Localiser train(const std::vector<Sample>& samples, const LocaliserSettings& settings,
                         LocaliserReport* report = nullptr);

  struct Prediction {
    Eigen::Vector3d position;        // metres
    int clamped = 0;                 // how many of the 13 inputs lay outside their limits and were clamped
    std::uint32_t clamped_mask = 0;  // bit k: input k (in sample_columns order) was clamped
  };
  // Throws std::invalid_argument for a NaN or infinite input: clamping it would invent a position.
  Prediction predict_checked(const std::array<double, 4>& pixels, const std::array<double, 9>& joints) const;
  Eigen::Vector3d predict(const std::array<double, 4>& pixels, const std::array<double, 9>& joints) const {
    return predict_checked(pixels, joints).position;
  }
  LocaliserErrors evaluate(const std::vector<Sample>& samples) const;

  // v scaled to [-1, 1], clamped; `clamped_mask` (optional) gets a bit per clamped input.
  Eigen::VectorXd scale_inputs(const std::array<double, 4>& pixels, const std::array<double, 9>& joints,
                               std::uint32_t* clamped_mask = nullptr) const;
  double scale_output(int axis, double metres) const;
  double unscale_output(int axis, double scaled) const;

  const std::array<Limits, input_count>& input_limits() const { return input_limits_; }
  const std::array<Limits, 3>& output_limits() const { return output_limits_; }
  const std::array<Mlp, 3>& networks() const { return nets_; }
  int image_width() const { return image_width_; }
  int image_height() const { return image_height_; }
  // What training recorded: settings, sizes, epochs and errors (free-form, kept in the model file).
  const nlohmann::json& training_info() const { return training_info_; }

  nlohmann::json to_json() const;
  static Localiser from_json(const nlohmann::json& j);  // throws std::runtime_error naming what is wrong
  void save(const std::filesystem::path& file) const;
  static Localiser load(const std::filesystem::path& file);

  // For tests and hand-made models: limits and nets must be consistent (13 inputs each, min < max).
  Localiser(std::array<Limits, input_count> input_limits, std::array<Limits, 3> output_limits, std::array<Mlp, 3> nets,
            int image_width = 640, int image_height = 480);

 private:
  Localiser() = default;
  std::array<Limits, input_count> input_limits_{};
  std::array<Limits, 3> output_limits_{};
  std::array<Mlp, 3> nets_;
  int image_width_ = 640, image_height_ = 480;
  nlohmann::json training_info_ = nlohmann::json::object();
};

}  // namespace cgpip::localise
