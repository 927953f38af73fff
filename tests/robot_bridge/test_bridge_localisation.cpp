// The bridge's two localisers behind one interface: triangulation recovers projected points, and the learned one
// answers what its model file answers.
#include <catch2/catch.hpp>

#include "cgpip/localise/localiser.hpp"
#include "cgpip/robot_bridge/localisation.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip;

TEST_CASE("bridge localisation: geometric, through the head model", "[bridge][localisation]") {
  const localise::Calibration c;
  const localise::HeadModel model(c);
  const auto estimator = robot_bridge::geometric_estimator(c);
  localise::Pose pose;
  pose.head = {-20, 0, 0, -10, 0, 3};
  pose.torso = {0, 0, 20};
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.4, 0.0, 0.03), Eigen::Vector3d(0.35, 0.1, 0.1)}) {
    const auto l = model.project(p, pose, localise::Eye::left), r = model.project(p, pose, localise::Eye::right);
    REQUIRE(l);
    REQUIRE(r);
    const auto got = estimator->locate(*l, *r, pose);
    REQUIRE(got);
    CHECK((*got - p).norm() < 1e-6);
    // Two pixels that are not the same point (rays 10 cm apart) give nothing, not a point in between.
    CHECK_FALSE(estimator->locate(*l, *r + Eigen::Vector2d(0, 60), pose));
  }
}

TEST_CASE("bridge localisation: learned, from the model file", "[bridge][localisation]") {
  std::vector<localise::Sample> samples;
  for (int i = 0; i < 60; ++i) {
    localise::Sample s;
    s.pixels = {100.0 + i, 120, 80.0 + i, 120};
    s.position = {0.2 + 0.004 * i, 0.0, -0.5};
    s.joints[8] = 20;
    samples.push_back(s);
  }
  localise::LocaliserSettings settings;
  settings.mlp.max_epochs = 50;
  settings.parallel = false;
  const auto model = localise::Localiser::train(samples, settings);
  test::TempDir dir("bridge_localisation");
  model.save(dir.path() / "model.json");
  const auto estimator = robot_bridge::learned_estimator(dir.path() / "model.json");
  localise::Pose pose;
  pose.torso[2] = 20;
  const auto got = estimator->locate({130, 120}, {110, 120}, pose);
  REQUIRE(got);
  CHECK((*got - model.predict({130, 120, 110, 120}, localise::joint_vector(pose))).norm() < 1e-9);
  CHECK(estimator->describe().find("model.json") != std::string::npos);
}
