// Instance label files: a 16-bit PNG round-trips exactly, resizing never blends labels, and files that are not
// labels are refused with their name and the cause.
#include "cgpip/instances/instance_labels_file.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <set>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "support/error_message.hpp"
#include "support/temp_dir.hpp"

using cgpip::instances::read_instance_labels;
using cgpip::test::error_message;

namespace {

cv::Mat some_labels16() {
  cv::Mat labels = cv::Mat::zeros(37, 53, CV_16UC1);
  cv::circle(labels, {10, 10}, 6, 1, cv::FILLED);
  cv::rectangle(labels, cv::Rect(20, 5, 15, 20), 300, cv::FILLED);
  cv::circle(labels, {45, 28}, 7, 65535, cv::FILLED);  // the largest 16-bit label must survive
  return labels;
}

}  // namespace

TEST_CASE("a 16-bit label PNG reads back as the same labels in CV_32SC1") {
  cgpip::test::TempDir dir("instance_labels");
  const cv::Mat labels = some_labels16();
  const auto path = dir.path() / "labels.png";
  REQUIRE(cv::imwrite(path.string(), labels));
  const cv::Mat read = read_instance_labels(path);
  REQUIRE(read.type() == CV_32SC1);
  cv::Mat expected;
  labels.convertTo(expected, CV_32S);
  CHECK(cv::countNonZero(read != expected) == 0);
  // An 8-bit label file is labels too.
  cv::Mat labels8;
  labels.convertTo(labels8, CV_8U, 1.0 / 300);
  REQUIRE(cv::imwrite((dir.path() / "labels8.png").string(), labels8));
  CHECK(read_instance_labels(dir.path() / "labels8.png").type() == CV_32SC1);
}

TEST_CASE("resized labels keep only labels the file has") {
  cgpip::test::TempDir dir("instance_labels");
  const auto path = dir.path() / "labels.png";
  REQUIRE(cv::imwrite(path.string(), some_labels16()));
  for (const cv::Size size : {cv::Size(101, 77), cv::Size(20, 15)}) {
    const cv::Mat read = read_instance_labels(path, size);
    REQUIRE(read.size() == size);
    std::set<int> values(read.begin<int>(), read.end<int>());
    CHECK(values == std::set<int>{0, 1, 300, 65535});  // linear interpolation would have made, say, 150
  }
  CHECK(read_instance_labels(path, cv::Size(53, 37)).size() == cv::Size(53, 37));
  CHECK_THAT(error_message<std::invalid_argument>([&] { read_instance_labels(path, cv::Size(0, 10)); }),
             Catch::Contains("0x10"));
}

TEST_CASE("files that are not instance labels are refused, naming the file and the cause") {
  cgpip::test::TempDir dir("instance_labels");
  const auto colour = dir.path() / "colour.png";
  REQUIRE(cv::imwrite(colour.string(), cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3))));
  const std::string colour_error = error_message<std::runtime_error>([&] { read_instance_labels(colour); });
  CHECK_THAT(colour_error, Catch::Contains("colour.png") && Catch::Contains("CV_8UC3"));

  const auto missing = dir.path() / "missing.png";
  CHECK_THAT(error_message<std::runtime_error>([&] { read_instance_labels(missing); }),
             Catch::Contains("missing.png") && Catch::Contains("file does not exist"));

  const auto garbage = dir.path() / "garbage.png";
  std::ofstream(garbage) << "not an image at all";
  CHECK_THAT(error_message<std::runtime_error>([&] { read_instance_labels(garbage); }),
             Catch::Contains("garbage.png") && Catch::Contains("not a PNG, JPEG, BMP or TIFF image"));

  // A PNG whose header claims 100000 x 100000 pixels: refused from the header, before any decoding.
  const auto bomb = dir.path() / "bomb.png";
  {
    std::ofstream out(bomb, std::ios::binary);
    const unsigned char head[] = {0x89, 'P', 'N', 'G',  '\r', '\n', 0x1a, '\n', 0,    0,  0, 13, 'I', 'H', 'D',
                                  'R',  0,   1,   0x86, 0xa0, 0,    1,    0x86, 0xa0, 16, 0, 0,  0,   0};
    out.write(reinterpret_cast<const char*>(head), sizeof head);
  }
  CHECK_THAT(error_message<std::runtime_error>([&] { read_instance_labels(bomb); }),
             Catch::Contains("bomb.png") && Catch::Contains("100000x100000"));
}
