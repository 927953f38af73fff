#include "cgpip/robot_bridge/localisation.hpp"

#include "cgpip/localise/localiser.hpp"

namespace cgpip::robot_bridge {

namespace {

class Learned final : public PositionEstimator {
 public:
  explicit Learned(std::filesystem::path file) : file_(std::move(file)), model_(localise::Localiser::load(file_)) {}
  std::optional<Eigen::Vector3d> locate(const Eigen::Vector2d& l, const Eigen::Vector2d& r,
                                        const localise::Pose& pose) const override {
    return model_.predict({l.x(), l.y(), r.x(), r.y()}, localise::joint_vector(pose));
  }
  std::string describe() const override { return "learned localiser " + file_.string(); }

 private:
  std::filesystem::path file_;
  localise::Localiser model_;
};

class Geometric final : public PositionEstimator {
 public:
  Geometric(const localise::Calibration& c, double max_gap, std::string source)
      : model_(c), max_gap_(max_gap), source_(std::move(source)) {}
  std::optional<Eigen::Vector3d> locate(const Eigen::Vector2d& l, const Eigen::Vector2d& r,
                                        const localise::Pose& pose) const override {
    const auto t = model_.triangulate(l, r, pose);
    if (!t || t->gap > max_gap_) return std::nullopt;
    return t->point;
  }
  std::string describe() const override { return "stereo triangulation (" + source_ + ")"; }

 private:
  localise::HeadModel model_;
  double max_gap_;
  std::string source_;
};

}  // namespace

std::unique_ptr<PositionEstimator> learned_estimator(const std::filesystem::path& model_json) {
  return std::make_unique<Learned>(model_json);
}
std::unique_ptr<PositionEstimator> geometric_estimator(const localise::Calibration& c, double max_gap) {
  return std::make_unique<Geometric>(c, max_gap, "calibration given in-process");
}
std::unique_ptr<PositionEstimator> geometric_estimator(const std::filesystem::path& file, double max_gap) {
  return std::make_unique<Geometric>(localise::load_calibration(file), max_gap, file.string());
}

}  // namespace cgpip::robot_bridge
