#include <catch2/catch.hpp>

#include "cgpip/datasets/image_size.hpp"

using namespace cgpip;

TEST_CASE("an image size is WIDTHxHEIGHT, digits only, each side 1..100000") {
  CHECK(parse_image_size("320x240") == cv::Size(320, 240));
  CHECK(parse_image_size("64X48") == cv::Size(64, 48));
  CHECK(parse_image_size("1x100000") == cv::Size(1, 100000));
  for (const char* bad : {"", "320", "320x", "x240", "0x240", "320x0", "-1x5", "+3x5", " 320x240", "320x240 ",
                          "320x240abc", "100001x5", "3.5x2", "320x240x2", "99999999999x2"}) {
    INFO(bad);
    CHECK_FALSE(parse_image_size(bad).has_value());
  }
}
