#pragma once
// Blob pixels in both eyes plus the head and torso joints -> a 3D point in the root frame, two ways:
// learned (thesis 3.5: localise::Localiser, no model of the body) or geometric (stereo triangulation through the
// calibrated head model). Both take the blob centroids, which is what the localiser's samples hold.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "cgpip/localise/head_model.hpp"

namespace cgpip::robot_bridge {

class PositionEstimator {
 public:
  virtual ~PositionEstimator() = default;
  // nullopt when the pixels do not give a point (parallel rays, a point behind the cameras, rays that miss each
  // other by more than the tolerance: usually two different blobs).
  virtual std::optional<Eigen::Vector3d> locate(const Eigen::Vector2d& left, const Eigen::Vector2d& right,
                                                const localise::Pose& pose) const = 0;
  virtual std::string describe() const = 0;
};

std::unique_ptr<PositionEstimator> learned_estimator(const std::filesystem::path& model_json);
// max_gap: how far (m) the two rays may miss each other.
std::unique_ptr<PositionEstimator> geometric_estimator(const localise::Calibration& calibration, double max_gap = 0.02);
std::unique_ptr<PositionEstimator> geometric_estimator(const std::filesystem::path& calibration_json,
                                                       double max_gap = 0.02);

}  // namespace cgpip::robot_bridge
