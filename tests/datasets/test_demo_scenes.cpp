#include "cgpip/datasets/dataset.hpp"
#include "cgpip/datasets/demo_scenes.hpp"

#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>
#include "support/files.hpp"
#include "support/temp_dir.hpp"

#include <unistd.h>

#include <cmath>

namespace fs = std::filesystem;
using cgpip::test::TempDir;

namespace {

bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

// Pixel counts summed over scenes, as the Type B fitness does.
struct Confusion {
  double tp = 0, fp = 0, tn = 0, fn = 0;
  void add(const cv::Mat& predicted, const cv::Mat& truth) {
    const double both = cv::countNonZero(predicted & truth);
    const double p = cv::countNonZero(predicted), t = cv::countNonZero(truth);
    tp += both;
    fp += p - both;
    fn += t - both;
    tn += double(truth.total()) - p - t + both;
  }
  double mcc() const {
    const double d = std::sqrt((tp + fp) * (tp + fn) * (tn + fp) * (tn + fn));
    return d == 0 ? 0 : (tp * tn - fp * fn) / d;
  }
};

// B - max(R, G): high on blue things, and negative on the red, green and yellow toys and the warm tables.
cv::Mat blueness(const cv::Mat& frame) {
  std::vector<cv::Mat> c;
  cv::split(frame, c);
  cv::Mat red_or_green, out;
  cv::max(c[1], c[2], red_or_green);
  cv::subtract(c[0], red_or_green, out);  // saturates at 0
  return out;
}

}  // namespace

TEST_CASE("demo scenes are deterministic") {
  const cgpip::DemoSceneOptions options;
  const cgpip::DemoScene a = cgpip::render_demo_scene(3, options), b = cgpip::render_demo_scene(3, options);
  CHECK(same_pixels(a.frame, b.frame));
  CHECK(same_pixels(a.mask, b.mask));
  CHECK_FALSE(same_pixels(a.frame, cgpip::render_demo_scene(4, options).frame));
  cgpip::DemoSceneOptions other = options;
  other.seed = 2;
  const cgpip::DemoScene c = cgpip::render_demo_scene(3, other);
  CHECK_FALSE(same_pixels(a.frame, c.frame));
  CHECK_FALSE(same_pixels(a.mask, c.mask));
  other = options;
  other.train = 1;
  other.validation = 40;  // the set's size does not change a scene
  CHECK(same_pixels(a.frame, cgpip::render_demo_scene(3, other).frame));
}

TEST_CASE("demo scene masks are 0/255 with a sensible foreground fraction") {
  for (std::uint64_t seed : {1u, 2u, 77u}) {
    cgpip::DemoSceneOptions options;
    options.seed = seed;
    for (std::size_t k = 0; k < 16; ++k) {
      const cgpip::DemoScene s = cgpip::render_demo_scene(k, options);
      INFO("seed " << seed << " scene " << k);
      REQUIRE(s.frame.type() == CV_8UC3);
      REQUIRE(s.mask.type() == CV_8UC1);
      CHECK(s.frame.size() == cv::Size(320, 240));
      CHECK(cv::countNonZero(s.mask == 0) + cv::countNonZero(s.mask == 255) == int(s.mask.total()));
      const double fraction = cv::countNonZero(s.mask) / double(s.mask.total());
      CHECK(fraction > 0.01);
      CHECK(fraction < 0.30);
    }
  }
  cgpip::DemoSceneOptions big;
  big.size = {640, 480};
  const cgpip::DemoScene s = cgpip::render_demo_scene(0, big);
  CHECK(s.frame.size() == cv::Size(640, 480));
  const double fraction = cv::countNonZero(s.mask) / double(s.mask.total());
  CHECK(fraction > 0.01);
  CHECK(fraction < 0.30);
  big.size = {32, 24};
  CHECK_THROWS_AS(cgpip::render_demo_scene(0, big), std::invalid_argument);
}

TEST_CASE("write_demo_scenes writes a dataset that load_dataset reads") {
  TempDir tmp;
  const fs::path dir = tmp.path() / "demo";
  cgpip::DemoSceneOptions options;
  options.train = 4;
  options.validation = 3;
  options.size = {160, 120};
  REQUIRE(cgpip::write_demo_scenes(dir, options) == 7u);
  CHECK(fs::exists(dir / "README.txt"));
  CHECK_THAT(cgpip::test::read_file(dir / "README.txt"), Catch::Contains("blue cup"));

  const cgpip::Dataset ds = cgpip::load_dataset(dir);
  REQUIRE(ds.train.size() == 4u);
  REQUIRE(ds.validation.size() == 3u);
  CHECK(ds.warnings.empty());
  CHECK(ds.plane_count() == 7u);
  CHECK(ds.train[0].name == "scene_00");
  CHECK(ds.validation[0].name == "scene_04");
  const cgpip::DemoScene scene5 = cgpip::render_demo_scene(5, options);
  CHECK(same_pixels(ds.validation[1].frame, scene5.frame));
  CHECK(same_pixels(ds.validation[1].target, scene5.mask));

  // The same options give byte-identical files; fewer scenes leave no stale ones behind.
  const fs::path again = tmp.path() / "again";
  cgpip::write_demo_scenes(again, options);
  CHECK(cgpip::test::read_file(dir / "images" / "scene_02.png") ==
        cgpip::test::read_file(again / "images" / "scene_02.png"));
  CHECK(cgpip::test::read_file(dir / "validation" / "masks" / "scene_06.png") ==
        cgpip::test::read_file(again / "validation" / "masks" / "scene_06.png"));
  options.train = 2;
  options.validation = 0;
  CHECK(cgpip::write_demo_scenes(again, options) == 2u);
  const cgpip::Dataset fewer = cgpip::load_dataset(again);
  CHECK(fewer.train.size() == 2u);
  CHECK(fewer.validation.empty());
  CHECK_FALSE(fs::exists(again / "validation"));
}

TEST_CASE("demo scenes are solvable by colour plus size, not by colour alone") {
  const cgpip::DemoSceneOptions options;  // the default set: the validation scenes follow the training ones
  std::vector<cgpip::DemoScene> scenes;
  for (std::size_t k = options.train; k < options.train + options.validation; ++k) {
    scenes.push_back(cgpip::render_demo_scene(k, options));
  }
  // Hand-made detector: blue-ness threshold, then an opening that removes the dice, marbles and pens.
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {13, 13});
  Confusion detector;
  for (const auto& s : scenes) {
    cv::Mat blue = blueness(s.frame) > 20;
    cv::morphologyEx(blue, blue, cv::MORPH_OPEN, kernel);
    detector.add(blue, s.mask);
  }
  // The best pure colour threshold, whatever its value.
  double colour_only = -1;
  int best_threshold = 0;
  for (int t = 0; t < 256; ++t) {
    Confusion c;
    for (const auto& s : scenes) c.add(blueness(s.frame) > t, s.mask);
    if (c.mcc() > colour_only) colour_only = c.mcc(), best_threshold = t;
  }
  WARN("demo calibration (validation scenes): blue-ness > 20 + opening 13x13 MCC "
       << detector.mcc() << "; best colour threshold (blue-ness > " << best_threshold << ") MCC " << colour_only);
  CHECK(detector.mcc() > 0.8);
  CHECK(colour_only < 0.99);
  CHECK(colour_only < detector.mcc());
}
