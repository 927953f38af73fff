#include "cgpip/datasets/dataset.hpp"
#include "support/mat_checks.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include "support/files.hpp"
#include "support/temp_dir.hpp"

#include <unistd.h>

namespace fs = std::filesystem;
using cgpip::test::TempDir;

using cgpip::test::only_0_and_255;

namespace {

void write_image(const fs::path& file, const cv::Mat& image) {
  fs::create_directories(file.parent_path());
  REQUIRE(cv::imwrite(file.string(), image));
}

// A small colour image and a mask with one square whose position encodes the stem's number.
cv::Mat frame_for(int k, cv::Size size = {8, 6}) {
  return cv::Mat(size, CV_8UC3, cv::Scalar(10 * k % 256, 100, 200 - k));
}
cv::Mat mask_for(int k, cv::Size size = {8, 6}) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
  mask(cv::Rect(k % (size.width - 1), 1, 2, 2)).setTo(255);
  return mask;
}

// n pairs named <prefix>00, <prefix>01, ... in dir/images and dir/masks.
std::vector<std::string> write_pairs(const fs::path& dir, int n, const std::string& prefix = "s") {
  std::vector<std::string> stems;
  for (int k = 0; k < n; ++k) {
    const std::string stem = prefix + (k < 10 ? "0" : "") + std::to_string(k);
    write_image(dir / "images" / (stem + ".png"), frame_for(k));
    write_image(dir / "masks" / (stem + ".png"), mask_for(k));
    stems.push_back(stem);
  }
  return stems;
}

std::vector<std::string> names(const std::vector<cgpip::Sample>& samples) {
  std::vector<std::string> out;
  for (const auto& s : samples) out.push_back(s.name);
  return out;
}

std::string error_of(const fs::path& dir, const cgpip::LoadOptions& options = {}) {
  try {
    cgpip::load_dataset(dir, options);
  } catch (const cgpip::DatasetError& e) {
    return e.what();
  }
  return "no DatasetError";
}

bool contains(const std::vector<std::string>& warnings, const std::string& a, const std::string& b) {
  for (const auto& w : warnings) {
    if (w.find(a) != std::string::npos && w.find(b) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("images and masks pair by stem across extensions") {
  TempDir tmp;
  const fs::path d = tmp.path() / "toys";
  write_image(d / "images" / "a.png", frame_for(1));
  write_image(d / "masks" / "a.bmp", mask_for(1));
  write_image(d / "images" / "b.JPG", frame_for(2));
  write_image(d / "masks" / "b.png", mask_for(2));
  write_image(d / "images" / "c.tiff", frame_for(3));
  write_image(d / "masks" / "c.Png", mask_for(3) / 255);  // a {0,1} mask is binary too
  write_image(d / "images" / "d.bmp", frame_for(4));
  write_image(d / "masks" / "d.tif", mask_for(4));
  cgpip::test::write_file(d / "images" / "index.csv", "not an image\n");
  write_image(d / "masks" / "orphan.png", mask_for(5));

  const cgpip::Dataset ds = cgpip::load_dataset(d);
  CHECK(ds.name == "toys");
  CHECK(ds.kind == cgpip::TargetKind::mask);
  CHECK(names(ds.train) == std::vector<std::string>{"a", "b", "c", "d"});
  CHECK(ds.validation.empty());
  CHECK(ds.plane_count() == 7u);
  for (int k = 0; k < 4; ++k) {
    const cgpip::Sample& s = ds.train[std::size_t(k)];
    INFO(s.name);
    CHECK(s.frame.type() == CV_8UC3);
    CHECK(s.planes.size() == 7u);
    REQUIRE(s.target.type() == CV_8UC1);
    CHECK(cv::countNonZero(s.target != mask_for(k + 1)) == 0);
    CHECK(s.image_path.filename().string().front() == s.name.front());
  }
  // Red plane of a lossless image = the R value written.
  CHECK(ds.train[0].planes[1].at<float>(0, 0) == 199.0f);
  REQUIRE(ds.warnings.size() == 1u);
  CHECK_THAT(ds.warnings[0], Catch::Contains("orphan.png"));
}

TEST_CASE("the fixed split: evenly spaced, even j train, odd j validation") {
  TempDir tmp;
  const fs::path d = tmp.path() / "split";
  const std::vector<std::string> stems = write_pairs(d, 13);

  SECTION("equal counts: m = 6 of 13") {
    cgpip::LoadOptions o;
    o.train_count = 3;
    o.validation_count = 3;
    const auto ds = cgpip::load_dataset(d, o);
    std::vector<std::string> train, validation;
    const std::size_t n = 13, m = 6;
    for (std::size_t j = 0; j < m; ++j) (j % 2 == 0 ? train : validation).push_back(stems[j * n / m]);
    CHECK(names(ds.train) == train);
    CHECK(names(ds.validation) == validation);
    CHECK(names(ds.train) == std::vector<std::string>{"s00", "s04", "s08"});
    CHECK(names(ds.validation) == std::vector<std::string>{"s02", "s06", "s10"});
  }
  SECTION("more asked than there are: all used, split in proportion") {
    cgpip::LoadOptions o;
    o.train_count = 10;
    o.validation_count = 10;
    const auto ds = cgpip::load_dataset(d, o);
    std::vector<std::string> train, validation;
    for (std::size_t j = 0; j < 13; ++j) (j % 2 == 0 ? train : validation).push_back(stems[j]);
    CHECK(names(ds.train) == train);
    CHECK(names(ds.validation) == validation);
    CHECK(contains(ds.warnings, "images", "asked for 20"));
  }
  SECTION("unequal counts spread the validation items") {
    cgpip::LoadOptions o;
    o.train_count = 6;
    o.validation_count = 2;
    const auto ds = cgpip::load_dataset(d, o);
    // Used: floor(j*13/8) = 0 1 3 4 6 8 9 11; validation at positions 2 and 6.
    CHECK(names(ds.train) == std::vector<std::string>{"s00", "s01", "s04", "s06", "s08", "s11"});
    CHECK(names(ds.validation) == std::vector<std::string>{"s03", "s09"});
  }
  SECTION("no validation: the first train_count by name") {
    cgpip::LoadOptions o;
    o.train_count = 2;
    const auto ds = cgpip::load_dataset(d, o);
    CHECK(names(ds.train) == std::vector<std::string>{"s00", "s01"});
    CHECK(ds.validation.empty());
  }
  SECTION("train_count 0 means all the others") {
    cgpip::LoadOptions o;
    o.validation_count = 4;
    const auto ds = cgpip::load_dataset(d, o);
    CHECK(ds.train.size() == 9u);
    CHECK(names(ds.validation) == std::vector<std::string>{"s01", "s04", "s08", "s11"});
  }
  SECTION("a validation folder wins over validation_count") {
    write_pairs(d / "validation", 3, "v");
    cgpip::LoadOptions o;
    o.train_count = 4;
    o.validation_count = 5;
    const auto ds = cgpip::load_dataset(d, o);
    CHECK(names(ds.train) == std::vector<std::string>{"s00", "s01", "s02", "s03"});
    CHECK(names(ds.validation) == std::vector<std::string>{"v00", "v01", "v02"});
  }
}

// A folder of two kinds of images told apart by prefix, as dsb2018_nuclei's stain_ and fluo_.
static fs::path write_mixed(const TempDir& tmp, int stained, int fluorescent) {
  const fs::path d = tmp.path() / "mixed";
  write_pairs(d, stained, "stain_");
  write_pairs(d, fluorescent, "fluo_");
  return d;
}

TEST_CASE("name_prefix keeps only matching stems") {
  TempDir tmp;
  const fs::path d = write_mixed(tmp, 3, 4);
  cgpip::LoadOptions o;
  o.name_prefix = "stain_";
  const auto ds = cgpip::load_dataset(d, o);
  CHECK(names(ds.train) == std::vector<std::string>{"stain_00", "stain_01", "stain_02"});
  CHECK(ds.warnings.empty());
  o.name_prefix = "none_";
  CHECK_THAT(error_of(d, o), Catch::Contains("no images") && Catch::Contains("none_"));
  // and says what the folder has instead, first and last by name.
  CHECK_THAT(error_of(d, o), Catch::Contains("it has 7 images, from fluo_00.png to stain_02.png"));
}

TEST_CASE("validation_half holds out half of the images name_prefix selects, and a validation folder wins over it") {
  TempDir tmp;
  const fs::path d = write_mixed(tmp, 6, 4);
  cgpip::LoadOptions o;
  o.validation_half = true;
  o.validation_count = 9;  // ignored
  auto ds = cgpip::load_dataset(d, o);
  CHECK(ds.train.size() == 5);
  CHECK(ds.validation.size() == 5);
  o.name_prefix = "stain_";
  ds = cgpip::load_dataset(d, o);
  CHECK(ds.train.size() == 3);
  CHECK(ds.validation.size() == 3);
  write_pairs(d / "validation", 2, "stain_v");
  ds = cgpip::load_dataset(d, o);
  CHECK(ds.train.size() == 6);
  CHECK(ds.validation.size() == 2);
}

TEST_CASE("loading errors name the offending file") {
  TempDir tmp;
  const fs::path d = tmp.path() / "bad";

  SECTION("missing folder") {
    CHECK_THAT(error_of(d), Catch::Contains(d.string()) && Catch::Contains("does not exist"));
  }
  SECTION("no images folder") {
    fs::create_directories(d / "masks");
    CHECK_THAT(error_of(d), Catch::Contains((d / "images").string()));
  }
  SECTION("no masks folder") {
    write_image(d / "images" / "a.png", frame_for(1));
    CHECK_THAT(error_of(d), Catch::Contains("masks/"));
  }
  SECTION("empty folder") {
    fs::create_directories(d / "images");
    fs::create_directories(d / "masks");
    CHECK_THAT(error_of(d), Catch::Contains((d / "images").string()) && Catch::Contains("no images"));
  }
  SECTION("missing mask") {
    write_pairs(d, 2);
    write_image(d / "images" / "lonely.png", frame_for(3));
    CHECK_THAT(error_of(d), Catch::Contains("lonely.png") && Catch::Contains("no mask"));
  }
  SECTION("size mismatch") {
    write_image(d / "images" / "a.png", frame_for(1, {8, 6}));
    write_image(d / "masks" / "a.png", mask_for(1, {9, 6}));
    const std::string e = error_of(d);
    CHECK_THAT(e,
               Catch::Contains((d / "masks" / "a.png").string()) && Catch::Contains("8x6") && Catch::Contains("9x6"));
  }
  SECTION("corrupt image") {
    write_pairs(d, 1);
    cgpip::test::write_file(d / "images" / "broken.png", "\x89PNG garbage, not a real image");
    write_image(d / "masks" / "broken.png", mask_for(1));
    CHECK_THAT(error_of(d), Catch::Contains("broken.png") && Catch::Contains("not a PNG, JPEG, BMP or TIFF image"));
  }
  SECTION("corrupt mask") {
    write_image(d / "images" / "a.png", frame_for(1));
    cgpip::test::write_file(d / "masks" / "a.jpg", "garbage");
    CHECK_THAT(error_of(d), Catch::Contains((d / "masks" / "a.jpg").string()));
  }
  SECTION("an image whose header declares more pixels than an image may have, before it is decoded") {
    write_pairs(d, 1);
    std::vector<unsigned char> png;
    REQUIRE(cv::imencode(".png", frame_for(1), png));
    png[18] = png[22] = 0x7f;  // 32520 x 32518 declared in a file of a hundred bytes
    cgpip::test::write_file(d / "images" / "bomb.png", std::string(png.begin(), png.end()));
    write_image(d / "masks" / "bomb.png", mask_for(1));
    CHECK_THAT(error_of(d), Catch::Contains("bomb.png") && Catch::Contains("header declares"));
  }
  SECTION("more images or pixels than the dataset may hold") {
    write_pairs(d, 5);
    cgpip::LoadOptions few;
    few.max_images = 4;
    CHECK_THAT(error_of(d, few), Catch::Contains("s04.png") && Catch::Contains("more than 4 images"));
    cgpip::LoadOptions small;
    small.max_pixels = 3 * 8 * 6;  // three of the 8x6 images
    CHECK_THAT(error_of(d, small), Catch::Contains("s03.png") && Catch::Contains("more than 144 pixels"));
    small.resize = cv::Size(4, 3);  // a quarter of the pixels: all five fit
    CHECK(cgpip::load_dataset(d, small).train.size() == 5);
    cgpip::LoadOptions huge;
    huge.resize = cv::Size(1 << 16, 1 << 16);
    CHECK_THAT(error_of(d, huge), Catch::Contains("invalid resize 65536x65536"));
  }
  SECTION("two images with one stem") {
    write_pairs(d, 1);
    write_image(d / "images" / "s00.bmp", frame_for(1));
    CHECK_THAT(error_of(d), Catch::Contains("s00.bmp") && Catch::Contains("s00.png"));
  }
  SECTION("different plane counts") {
    write_pairs(d, 1);
    const std::vector<cv::Mat> pages(3, cv::Mat(6, 8, CV_8UC1, cv::Scalar(5)));
    REQUIRE(cv::imwritemulti((d / "images" / "stack.tif").string(), pages));
    write_image(d / "masks" / "stack.png", mask_for(1));
    CHECK_THAT(error_of(d), Catch::Contains("stack.tif") && Catch::Contains("planes"));
  }
}

TEST_CASE("non-binary and empty masks are warnings") {
  TempDir tmp;
  const fs::path d = tmp.path() / "warn";
  write_pairs(d, 1);
  cv::Mat soft = cv::Mat::zeros(6, 8, CV_8UC1);
  soft(cv::Rect(0, 0, 4, 3)).setTo(255);
  soft(cv::Rect(4, 0, 2, 3)).setTo(100);  // an anti-aliased edge
  write_image(d / "images" / "soft.png", frame_for(2));
  write_image(d / "masks" / "soft.png", soft);
  write_image(d / "images" / "none.png", frame_for(3));
  write_image(d / "masks" / "none.png", cv::Mat::zeros(6, 8, CV_8UC1));

  const auto ds = cgpip::load_dataset(d);
  CHECK(ds.warnings.size() == 2u);
  CHECK(contains(ds.warnings, "soft.png", "non-zero is foreground"));
  CHECK(contains(ds.warnings, "none.png", "no foreground"));
  const cgpip::Sample& s = ds.train[2];
  REQUIRE(s.name == "soft");
  CHECK(cv::countNonZero(s.target) == 18);
  CHECK(only_0_and_255(s.target));
}

TEST_CASE("a multi-page TIFF gives one plane per page") {
  TempDir tmp;
  const fs::path d = tmp.path() / "stack";
  std::vector<cv::Mat> pages;
  for (int p = 0; p < 4; ++p) {
    cv::Mat page(6, 8, CV_8UC1);
    for (int i = 0; i < 48; ++i) page.at<std::uint8_t>(i / 8, i % 8) = std::uint8_t(p * 50 + i);
    pages.push_back(page);
  }
  fs::create_directories(d / "images");
  REQUIRE(cv::imwritemulti((d / "images" / "a.tif").string(), pages));
  write_image(d / "masks" / "a.png", mask_for(1));

  const auto ds = cgpip::load_dataset(d);
  REQUIRE(ds.plane_count() == 4u);
  const cgpip::Sample& s = ds.train[0];
  for (int p = 0; p < 4; ++p) {
    REQUIRE(s.planes[std::size_t(p)].type() == CV_32FC1);
    cv::Mat expected;
    pages[std::size_t(p)].convertTo(expected, CV_32F);
    CHECK(cv::norm(s.planes[std::size_t(p)], expected, cv::NORM_INF) == 0.0);
  }
  CHECK(s.frame.size() == cv::Size(8, 6));
}

TEST_CASE("resize scales frames, planes and masks") {
  TempDir tmp;
  const fs::path d = tmp.path() / "resize";
  cv::Mat frame(30, 40, CV_8UC3, cv::Scalar(20, 40, 60));
  cv::Mat mask = cv::Mat::zeros(30, 40, CV_8UC1);
  cv::circle(mask, {20, 15}, 9, cv::Scalar(255), cv::FILLED);
  write_image(d / "images" / "a.png", frame);
  write_image(d / "masks" / "a.png", mask);
  cgpip::LoadOptions o;
  o.resize = cv::Size(20, 15);
  const auto ds = cgpip::load_dataset(d, o);
  const cgpip::Sample& s = ds.train[0];
  CHECK(s.frame.size() == cv::Size(20, 15));
  CHECK(s.target.size() == cv::Size(20, 15));
  for (const cv::Mat& plane : s.planes) CHECK(plane.size() == cv::Size(20, 15));
  CHECK(only_0_and_255(s.target));
  const double fraction = cv::countNonZero(s.target) / 300.0;
  CHECK(fraction == Approx(cv::countNonZero(mask) / 1200.0).margin(0.05));
  CHECK(s.planes[3].at<float>(7, 10) == 20.0f);
}

TEST_CASE("Type A: targets/ are grey CV_32FC1 images") {
  TempDir tmp;
  const fs::path d = tmp.path() / "denoise";
  cv::Mat target(6, 8, CV_8UC3, cv::Scalar(10, 100, 200));
  write_image(d / "images" / "a.png", frame_for(1));
  write_image(d / "targets" / "a.png", target);
  const auto ds = cgpip::load_dataset(d);
  CHECK(ds.kind == cgpip::TargetKind::image);
  const cv::Mat& t = ds.train[0].target;
  REQUIRE(t.type() == CV_32FC1);
  CHECK(std::abs(t.at<float>(3, 3) - (0.299f * 200 + 0.587f * 100 + 0.114f * 10)) <= 1.0f);
  CHECK(ds.warnings.empty());
}

TEST_CASE("load_sample reads one image without a target") {
  TempDir tmp;
  const fs::path file = tmp.path() / "one.png";
  write_image(file, cv::Mat(6, 8, CV_8UC1, cv::Scalar(42)));
  const cgpip::Sample s = cgpip::load_sample(file, nullptr, cgpip::TargetKind::mask, cv::Size(4, 3));
  CHECK(s.name == "one");
  CHECK(s.frame.type() == CV_8UC1);
  CHECK(s.frame.size() == cv::Size(4, 3));
  CHECK(s.planes.size() == 7u);
  CHECK(s.target.empty());
  const fs::path missing = tmp.path() / "missing.png";
  CHECK_THROWS_WITH(cgpip::load_sample(missing, nullptr, cgpip::TargetKind::mask, std::nullopt),
                    Catch::Contains("missing.png"));
}

TEST_CASE("load_dataset reads labels16/ as instance labels at the target's size, and warns of an image without") {
  TempDir dir("dataset_labels");
  const auto stems = write_pairs(dir.path(), 3);
  // 16-bit labels of two objects, 1 and 700, for the first two images; the third has none.
  for (int k = 0; k < 2; ++k) {
    cv::Mat labels = cv::Mat::zeros(6, 8, CV_16UC1);
    labels(cv::Rect(0, 0, 2, 2)).setTo(1);
    labels(cv::Rect(4 + k, 2, 2, 2)).setTo(700);
    write_image(dir.path() / "labels16" / (stems[static_cast<std::size_t>(k)] + ".png"), labels);
  }
  cgpip::LoadOptions options;
  options.resize = cv::Size(16, 12);
  const cgpip::Dataset d = cgpip::load_dataset(dir.path(), options);
  REQUIRE(d.train.size() == 3);
  for (int k = 0; k < 2; ++k) {
    const cv::Mat& labels = d.train[static_cast<std::size_t>(k)].instances;
    REQUIRE(labels.type() == CV_32SC1);
    CHECK(labels.size() == cv::Size(16, 12));
    CHECK(labels.at<int>(1, 1) == 1);
    CHECK(labels.at<int>(5, 2 * (4 + k) + 1) == 700);  // nearest neighbour: no label invented between them
    CHECK(cv::countNonZero(labels) == 2 * 16);
  }
  CHECK(d.train[2].instances.empty());
  CHECK(std::any_of(d.warnings.begin(), d.warnings.end(), [&](const std::string& w) {
    return w.find(stems[2]) != std::string::npos && w.find("no instance labels") != std::string::npos;
  }));
  // Without labels16/ nothing is read or said.
  TempDir plain("dataset_nolabels");
  write_pairs(plain.path(), 2);
  const cgpip::Dataset p = cgpip::load_dataset(plain.path());
  CHECK(p.train.front().instances.empty());
  CHECK(p.warnings.empty());
  // A label file that is not labels is refused, naming it.
  write_image(dir.path() / "labels16" / (stems[2] + ".png"), cv::Mat(6, 8, CV_8UC3, cv::Scalar(1, 2, 3)));
  CHECK_THAT(error_of(dir.path()), Catch::Contains(stems[2] + ".png"));
}
