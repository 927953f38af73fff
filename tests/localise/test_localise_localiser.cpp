#include <cmath>
#include <filesystem>

#include <catch2/catch.hpp>

#include "cgpip/localise/localiser.hpp"
#include "localise/test_localise_support.hpp"
#include "support/files.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip::localise;

namespace {

// A model with untrained nets and the default limits, for the scaling rules.
Localiser untrained(int width = 640, int height = 480) {
  return Localiser(default_input_limits(width, height), default_output_limits(),
                   {Mlp(13, 10, 1), Mlp(13, 10, 2), Mlp(13, 10, 3)}, width, height);
}

const std::array<double, 4> centre_pixels{320, 240, 320, 240};
const std::array<double, 9> zero_joints{0, 0, 0, 0, 0, 2.5, 0, 0, 25};

}  // namespace

TEST_CASE("localise: the default limits are those of thesis tables 3.3 and 3.4") {
  const auto in = default_input_limits();
  CHECK(in[0] == Limits{0, 640});
  CHECK(in[1] == Limits{0, 480});
  CHECK(in[2] == Limits{0, 640});
  CHECK(in[3] == Limits{0, 480});
  const std::array<Limits, 9> joints{
      {{-25, 25}, {-25, 25}, {-10, 10}, {-20, 20}, {-15, 15}, {0, 5}, {-20, 20}, {-20, 20}, {0, 50}}};
  for (int k = 0; k < 9; ++k) CHECK(in[4 + k] == joints[k]);
  const auto out = default_output_limits();
  CHECK(out[0] == Limits{0.1, 0.6});
  CHECK(out[1] == Limits{-0.7, 0.3});
  CHECK(out[2] == Limits{-1.2, -0.2});
  const auto small = default_input_limits(320, 240);
  CHECK(small[2] == Limits{0, 320});
  CHECK(small[3] == Limits{0, 240});
}

TEST_CASE("localise: inputs scale to [-1, 1] by their limits; outside values are clamped and counted") {
  const Localiser m = untrained();
  std::uint32_t mask = 1234;
  Eigen::VectorXd v = m.scale_inputs({0, 480, 160, 120}, {-25, 25, 0, 10, -15, 5, 0, 0, 50}, &mask);
  CHECK(mask == 0);
  const double expected[13] = {-1, 1, -0.5, -0.5, -1, 1, 0, 0.5, -1, 1, 0, 0, 1};
  for (int k = 0; k < 13; ++k) CHECK(v(k) == Approx(expected[k]));

  const auto p = m.predict_checked({700, 240, -5, 240}, {0, 0, 11, 0, 0, 2.5, 0, 0, 25});
  CHECK(p.clamped == 3);
  CHECK(p.clamped_mask == ((1u << 0) | (1u << 2) | (1u << 6)));
  v = m.scale_inputs({700, 240, -5, 240}, {0, 0, 11, 0, 0, 2.5, 0, 0, 25});
  CHECK(v(0) == 1);
  CHECK(v(2) == -1);
  CHECK(v(6) == 1);
  // Clamped inputs predict what the limit itself predicts.
  CHECK(p.position == m.predict({640, 240, 0, 240}, {0, 0, 10, 0, 0, 2.5, 0, 0, 25}));

  CHECK_THROWS_WITH(m.predict({std::nan(""), 0, 0, 0}, zero_joints), Catch::Contains("xL"));
  CHECK_THROWS_WITH(m.predict(centre_pixels, {0, 0, 0, 0, std::numeric_limits<double>::infinity(), 0, 0, 0, 0}),
                    Catch::Contains("eye1"));
}

TEST_CASE("localise: outputs map through the limits, and the net's sigmoid covers them") {
  const Localiser m = untrained();
  CHECK(m.scale_output(0, 0.1) == Approx(-1));
  CHECK(m.scale_output(1, 0.3) == Approx(1));
  CHECK(m.scale_output(2, -0.7) == Approx(0));
  for (int a = 0; a < 3; ++a)
    for (double s : {-1.0, -0.3, 0.0, 0.8, 1.0})
      CHECK(m.scale_output(a, m.unscale_output(a, s)) == Approx(s).margin(1e-12));
  // Every prediction lies inside the output limits: the net's output is a sigmoid.
  const Eigen::Vector3d p = m.predict(centre_pixels, zero_joints);
  for (int a = 0; a < 3; ++a) {
    CHECK(p(a) > m.output_limits()[a].min);
    CHECK(p(a) < m.output_limits()[a].max);
  }
}

TEST_CASE("localise: learns a stereo head on a rotating neck to a few millimetres") {
  const testing::StereoHead head;
  const auto samples = head.samples(800, 7);
  LocaliserSettings s;
  s.mlp.max_epochs = 1500;
  s.seed = 3;
  LocaliserReport r;
  const Localiser m = Localiser::train(samples, s, &r);
  CHECK(r.train_count == 640);
  CHECK(r.test_count == 160);
  CHECK(r.warnings.empty());
  CHECK(m.output_limits() == default_output_limits());  // the path stays inside table 3.4
  for (int a = 0; a < 3; ++a) {
    INFO("axis " << a << ": test MAE " << r.test.axes[a].mae_mm << " mm, RMS " << r.test.axes[a].rms_mm << " mm after "
                 << r.training[a].epochs << " epochs");
    CHECK(r.test.axes[a].mae_mm < 10);
    CHECK(r.test.axes[a].rms_mm < 12);
    CHECK(r.training[a].train_error.back() < r.training[a].train_error.front());
  }
  INFO("mean Euclidean test error " << r.test.mean_euclidean_mm << " mm");
  CHECK(r.test.mean_euclidean_mm < 15);

  // Unseen poses and points on the same path, from another draw.
  const LocaliserErrors fresh = m.evaluate(head.samples(200, 99));
  CHECK(fresh.mean_euclidean_mm < 15);
  CHECK(fresh.clamped_inputs == 0);

  SECTION("save, load: identical predictions, limits and training record") {
    const cgpip::test::TempDir tmp("localise_model");
    const auto file = tmp.path() / "model.json";
    m.save(file);
    const Localiser back = Localiser::load(file);
    CHECK(back.input_limits() == m.input_limits());
    CHECK(back.output_limits() == m.output_limits());
    for (int a = 0; a < 3; ++a) CHECK(back.networks()[a] == m.networks()[a]);
    for (const Sample& x : head.samples(50, 5))
      CHECK(back.predict(x.pixels, x.joints) == m.predict(x.pixels, x.joints));
    CHECK(back.training_info()["axes"]["Y"]["test_mae_mm"].get<double>() == r.test.axes[1].mae_mm);
  }
}

TEST_CASE("localise: training is deterministic for a seed and the split follows it") {
  const auto samples = testing::StereoHead{}.samples(60, 1);
  LocaliserSettings s;
  s.mlp.max_epochs = 5;
  s.seed = 21;
  LocaliserReport r1, r2, r3;
  const Localiser a = Localiser::train(samples, s, &r1);
  s.parallel = false;  // threads must not change the result
  const Localiser b = Localiser::train(samples, s, &r2);
  for (int k = 0; k < 3; ++k) CHECK(a.networks()[k] == b.networks()[k]);
  CHECK(r1.test.axes[0].mae_mm == r2.test.axes[0].mae_mm);
  CHECK(r1.train_count == 48);
  CHECK(r1.test_count == 12);
  s.seed = 22;
  const Localiser c = Localiser::train(samples, s, &r3);
  CHECK_FALSE(a.networks()[0] == c.networks()[0]);
}

TEST_CASE("localise: output limits widen to training positions outside table 3.4, with a margin") {
  auto samples = testing::StereoHead{}.samples(50, 2);
  samples[0].position.x() = 0.75;  // beyond X max 0.6
  samples[1].position.z() = -1.5;  // beyond Z min -1.2
  LocaliserSettings s;
  s.mlp.max_epochs = 2;
  s.test_fraction = 0;  // both outliers in the training set
  LocaliserReport r;
  const Localiser m = Localiser::train(samples, s, &r);
  CHECK(m.output_limits()[0].min == 0.1);
  CHECK(m.output_limits()[0].max == Approx(0.75 + 0.05 * 0.5));
  CHECK(m.output_limits()[1] == Limits{-0.7, 0.3});
  CHECK(m.output_limits()[2].min == Approx(-1.5 - 0.05 * 1.0));
  CHECK(m.output_limits()[2].max == -0.2);
  REQUIRE(r.warnings.size() == 2);
  CHECK_THAT(r.warnings[0], Catch::StartsWith("X:") && Catch::Contains("widened"));
  CHECK_THAT(r.warnings[1], Catch::StartsWith("Z:"));
  // The model file records the limits it was trained with.
  const nlohmann::json j = m.to_json();
  CHECK(j["outputs"][0]["max"].get<double>() == m.output_limits()[0].max);
  CHECK(Localiser::from_json(j).output_limits() == m.output_limits());
}

TEST_CASE("localise: output limits can follow the training positions' own range instead of table 3.4") {
  const auto samples = testing::StereoHead{}.samples(50, 2);
  LocaliserSettings s;
  s.mlp.max_epochs = 2;
  s.test_fraction = 0;
  s.output_limits_from_data = true;
  const Localiser m = Localiser::train(samples, s);
  for (int a = 0; a < 3; ++a) {
    double lo = samples[0].position(a), hi = lo;
    for (const auto& p : samples) lo = std::min(lo, p.position(a)), hi = std::max(hi, p.position(a));
    const double margin = 0.05 * std::max(hi - lo, 1e-3);
    CHECK(m.output_limits()[a].min == Approx(lo - margin));
    CHECK(m.output_limits()[a].max == Approx(hi + margin));
  }
}

TEST_CASE("localise: clamped training inputs and a wrong image size are reported") {
  auto samples = testing::StereoHead{}.samples(40, 3);
  samples[3].joints[2] = 14;  // neck2 beyond +-10
  samples[4].joints[2] = -12;
  LocaliserSettings s;
  s.mlp.max_epochs = 1;
  s.image_width = 1280;  // the samples come from 640x480 images
  s.image_height = 960;
  LocaliserReport r;
  Localiser::train(samples, s, &r);
  CHECK(r.clamped_per_input[6] == 2);
  REQUIRE(r.warnings.size() == 2);
  CHECK_THAT(r.warnings[0], Catch::StartsWith("neck2: 2 values"));
  CHECK_THAT(r.warnings[1], Catch::Contains("image size"));
}

TEST_CASE("localise: refuses too few or non-finite samples, and malformed models") {
  LocaliserSettings s;
  s.mlp.max_epochs = 1;
  CHECK_THROWS_AS(Localiser::train({}, s), std::invalid_argument);
  CHECK_THROWS_AS(Localiser::train(testing::StereoHead{}.samples(9, 1), s), std::invalid_argument);
  auto samples = testing::StereoHead{}.samples(20, 1);
  samples[7].position.y() = std::nan("");
  CHECK_THROWS_WITH(Localiser::train(samples, s), Catch::Contains("sample 8"));

  const nlohmann::json good = untrained().to_json();
  nlohmann::json j = good;
  j["format"] = "something";
  CHECK_THROWS_WITH(Localiser::from_json(j), Catch::Contains("cgpip-localiser"));
  j = good;
  std::swap(j["inputs"][0], j["inputs"][1]);
  CHECK_THROWS_WITH(Localiser::from_json(j), Catch::Contains("inputs[0] must be xL"));
  j = good;
  j["outputs"][2]["network"]["w_out"] = {1, 2};
  CHECK_THROWS_WITH(Localiser::from_json(j), Catch::Contains("Z") && Catch::Contains("w_out"));
  j = good;
  j["inputs"][4]["max"] = -30;
  CHECK_THROWS_WITH(Localiser::from_json(j), Catch::Contains("neck0"));
  const cgpip::test::TempDir tmp("localise_bad_model");
  const auto file = tmp.path() / "model.json";
  cgpip::test::write_file(file, "{ not json");
  CHECK_THROWS_WITH(Localiser::load(file), Catch::Contains("not JSON"));
}
