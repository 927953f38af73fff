#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/datasets/dataset_writer.hpp"
#include "support/files.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip;
namespace fs = std::filesystem;

namespace {

cv::Mat frame(int seed) {
  // Its own generator, so the same seed gives the same pixels on every call.
  cv::Mat m(24, 32, CV_8UC3);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  rng.fill(m, cv::RNG::UNIFORM, cv::Scalar::all(seed), cv::Scalar::all(seed + 100));
  return m;
}

cv::Mat mask(int x) {
  cv::Mat m = cv::Mat::zeros(24, 32, CV_8UC1);
  m(cv::Rect(x, 4, 8, 8)).setTo(255);
  return m;
}

}  // namespace

TEST_CASE("dataset writer: what it writes, load_dataset reads back pixel for pixel") {
  test::TempDir tmp("writer");
  DatasetWriter writer(tmp.path() / "set");
  const fs::path written = writer.write(DatasetPart::train, "a", frame(1), mask(2));
  writer.write(DatasetPart::train, "b", frame(7), mask(9));
  writer.write(DatasetPart::validation, "c", frame(3), mask(20));
  CHECK(written == tmp.path() / "set" / "images" / "a.png");
  CHECK(writer.written() == 3);

  const Dataset d = load_dataset(tmp.path() / "set");
  REQUIRE(d.train.size() == 2);
  REQUIRE(d.validation.size() == 1);
  CHECK(d.train[1].name == "b");
  CHECK(cv::norm(d.train[1].frame, frame(7), cv::NORM_INF) == 0);
  CHECK(cv::norm(d.train[1].target, mask(9), cv::NORM_INF) == 0);
  CHECK(cv::norm(d.validation[0].target, mask(20), cv::NORM_INF) == 0);
}

TEST_CASE("dataset writer: owned files from an earlier write go, nobody else's do") {
  test::TempDir tmp("writer");
  const fs::path root = tmp.path() / "set";
  {
    DatasetWriter first(root, {.owned_prefix = "scene_"});
    for (int k = 0; k < 3; ++k) first.write(DatasetPart::train, "scene_" + std::to_string(k), frame(k), mask(k));
    first.write(DatasetPart::validation, "scene_9", frame(9), mask(9));
  }
  cgpip::test::write_file(root / "images" / "mine.png", "not ours");
  SECTION("fewer samples leave no stale ones") {
    DatasetWriter again(root, {.owned_prefix = "scene_"});
    again.write(DatasetPart::train, "scene_0", frame(0), mask(0));
    CHECK_FALSE(fs::exists(root / "images" / "scene_2.png"));
    CHECK_FALSE(fs::exists(root / "masks" / "scene_2.png"));
    CHECK(fs::exists(root / "images" / "mine.png"));
    CHECK_FALSE(fs::exists(root / "validation" / "images" / "scene_9.png"));
  }
  SECTION("without validation, an old validation folder of ours is removed, one with other files is kept") {
    cgpip::test::write_file(root / "validation" / "masks" / "theirs.png", "x");
    DatasetWriter again(root, {.validation = false, .owned_prefix = "scene_"});
    CHECK(fs::exists(root / "validation" / "masks" / "theirs.png"));
    CHECK_FALSE(fs::exists(root / "validation" / "images"));
    fs::remove(root / "validation" / "masks" / "theirs.png");
    DatasetWriter third(root, {.validation = false, .owned_prefix = "scene_"});
    CHECK_FALSE(fs::exists(root / "validation"));
    CHECK_THROWS_AS(third.write(DatasetPart::validation, "v", frame(1), mask(1)), DatasetError);
  }
}

TEST_CASE("dataset writer: image targets go to targets/ as 8 bit, and errors name the file") {
  test::TempDir tmp("writer");
  cv::Mat target(24, 32, CV_32FC1, cv::Scalar(128.0f));
  DatasetWriter writer(tmp.path() / "filter", {.kind = TargetKind::image, .validation = false, .owned_prefix = ""});
  writer.write(DatasetPart::train, "t", frame(5), target);
  const cv::Mat back = cv::imread((tmp.path() / "filter" / "targets" / "t.png").string(), cv::IMREAD_UNCHANGED);
  REQUIRE(back.type() == CV_8UC1);
  CHECK(back.at<std::uint8_t>(3, 3) == 128);
  CHECK(load_dataset(tmp.path() / "filter").kind == TargetKind::image);

  cgpip::test::write_file(tmp.path() / "blocked", "a file where the folder should be");
  try {
    DatasetWriter bad(tmp.path() / "blocked");
    FAIL("a folder under a file was made");
  } catch (const DatasetError& e) {
    CHECK_THAT(e.what(), Catch::Contains("blocked"));
  }
}
