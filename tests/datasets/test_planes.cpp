#include "cgpip/datasets/planes.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

namespace {

cv::Mat bgr_image(std::initializer_list<cv::Vec3b> pixels) {
  cv::Mat image(1, int(pixels.size()), CV_8UC3);
  int x = 0;
  for (const cv::Vec3b& p : pixels) image.at<cv::Vec3b>(0, x++) = p;
  return image;
}

// HSV hue in degrees from the textbook formula, independent of OpenCV.
double hue_degrees(double r, double g, double b) {
  const double v = std::max({r, g, b}), m = std::min({r, g, b});
  if (v == m) return 0;
  double h = v == r ? 60 * (g - b) / (v - m) : v == g ? 120 + 60 * (b - r) / (v - m) : 240 + 60 * (r - g) / (v - m);
  return h < 0 ? h + 360 : h;
}

}  // namespace

TEST_CASE("colour plane names are in the spec's order") {
  const auto names = cgpip::colour_plane_names();
  REQUIRE(names.size() == std::size_t(cgpip::kColourPlanes));
  CHECK(names[0] == "grey");
  CHECK(names[1] == "red");
  CHECK(names[3] == "blue");
  CHECK(names[4] == "hue");
  CHECK(names[6] == "value");
}

TEST_CASE("frame_to_planes matches per-pixel formulas") {
  const cv::Mat frame = bgr_image({{0, 0, 255},
                                   {0, 255, 0},
                                   {255, 0, 0},
                                   {30, 92, 200},
                                   {200, 92, 30},
                                   {17, 130, 64},
                                   {250, 250, 250},
                                   {0, 0, 0},
                                   {120, 10, 90}});
  const std::vector<cv::Mat> planes = cgpip::frame_to_planes(frame);
  REQUIRE(planes.size() == 7u);
  for (const cv::Mat& plane : planes) {
    CHECK(plane.type() == CV_32FC1);
    CHECK(plane.size() == frame.size());
  }
  for (int x = 0; x < frame.cols; ++x) {
    const cv::Vec3b p = frame.at<cv::Vec3b>(0, x);
    const double b = p[0], g = p[1], r = p[2];
    const double v = std::max({r, g, b}), m = std::min({r, g, b});
    INFO("pixel " << x << " BGR " << b << "," << g << "," << r);
    CHECK(std::abs(planes[0].at<float>(0, x) - (0.299 * r + 0.587 * g + 0.114 * b)) <= 1.0);
    CHECK(planes[1].at<float>(0, x) == float(r));
    CHECK(planes[2].at<float>(0, x) == float(g));
    CHECK(planes[3].at<float>(0, x) == float(b));
    CHECK(planes[6].at<float>(0, x) == float(v));
    const double s = v == 0 ? 0 : 255 * (v - m) / v;
    CHECK(std::abs(planes[5].at<float>(0, x) - s) <= 1.0);
    if (v != m) {
      // COLOR_BGR2HSV_FULL: degrees * 256 / 360, wrapping at 256.
      const double expected = std::fmod(hue_degrees(r, g, b) * 256.0 / 360.0, 256.0);
      const double got = planes[4].at<float>(0, x);
      const double distance = std::min(std::abs(got - expected), 256 - std::abs(got - expected));
      CHECK(distance <= 1.0);
    }
  }
  // The primaries, exactly: red at 0, green at a third and blue at two thirds of the hue circle.
  CHECK(planes[4].at<float>(0, 0) == 0.0f);
  CHECK(planes[4].at<float>(0, 1) == 85.0f);
  CHECK(planes[4].at<float>(0, 2) == 171.0f);
  for (const cv::Mat& plane : planes) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(plane, &lo, &hi);
    CHECK(lo >= 0.0);
    CHECK(hi <= 255.0);
  }
}

TEST_CASE("a grey frame gives 7 planes: grey = R = G = B = V, H = S = 0") {
  cv::Mat grey(2, 3, CV_8UC1);
  const std::uint8_t values[] = {0, 1, 77, 128, 200, 255};
  for (int i = 0; i < 6; ++i) grey.at<std::uint8_t>(i / 3, i % 3) = values[i];
  const std::vector<cv::Mat> planes = cgpip::frame_to_planes(grey);
  REQUIRE(planes.size() == 7u);
  for (int i = 0; i < 6; ++i) {
    const int y = i / 3, x = i % 3;
    const float v = values[i];
    INFO("value " << v);
    for (int p : {0, 1, 2, 3, 6}) CHECK(planes[p].at<float>(y, x) == v);
    CHECK(planes[4].at<float>(y, x) == 0.0f);
    CHECK(planes[5].at<float>(y, x) == 0.0f);
  }
}

TEST_CASE("BGRA drops alpha and 16-bit frames are scaled to 8 bit") {
  cv::Mat bgra(1, 1, CV_8UC4, cv::Scalar(10, 20, 30, 7));
  const auto from_bgra = cgpip::frame_to_planes(bgra);
  CHECK(from_bgra[1].at<float>(0, 0) == 30.0f);
  CHECK(from_bgra[3].at<float>(0, 0) == 10.0f);

  cv::Mat sixteen(1, 2, CV_16UC3);
  sixteen.at<cv::Vec3w>(0, 0) = {65535, 0, 257 * 100};
  sixteen.at<cv::Vec3w>(0, 1) = {257 * 3, 257 * 40, 257 * 255};
  const auto from16 = cgpip::frame_to_planes(sixteen);
  CHECK(from16[3].at<float>(0, 0) == 255.0f);
  CHECK(from16[2].at<float>(0, 0) == 0.0f);
  CHECK(from16[1].at<float>(0, 0) == 100.0f);
  CHECK(from16[1].at<float>(0, 1) == 255.0f);
  CHECK(from16[2].at<float>(0, 1) == 40.0f);

  cv::Mat grey16(1, 1, CV_16UC1, cv::Scalar(257 * 9));
  CHECK(cgpip::to_8bit_frame(grey16).type() == CV_8UC1);
  CHECK(cgpip::frame_to_planes(grey16)[0].at<float>(0, 0) == 9.0f);
}

TEST_CASE("unsupported frame types throw, naming the type") {
  auto message_of = [](const cv::Mat& frame) -> std::string {
    try {
      cgpip::frame_to_planes(frame);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  CHECK_THAT(message_of(cv::Mat(2, 2, CV_32FC3, cv::Scalar::all(1))), Catch::Contains("CV_32FC3"));
  CHECK_THAT(message_of(cv::Mat(2, 2, CV_8UC2, cv::Scalar::all(1))), Catch::Contains("CV_8UC2"));
  CHECK_THAT(message_of(cv::Mat(2, 2, CV_16SC1, cv::Scalar::all(1))), Catch::Contains("CV_16SC1"));
  CHECK_THROWS_AS(cgpip::frame_to_planes(cv::Mat()), std::invalid_argument);
}

TEST_CASE("page_to_plane gives one grey plane") {
  cv::Mat colour(1, 1, CV_8UC3, cv::Scalar(0, 0, 255));
  const cv::Mat plane = cgpip::page_to_plane(colour);
  CHECK(plane.type() == CV_32FC1);
  CHECK(std::abs(plane.at<float>(0, 0) - 0.299f * 255) <= 1.0f);
  cv::Mat page16(1, 1, CV_16UC1, cv::Scalar(65535));
  CHECK(cgpip::page_to_plane(page16).at<float>(0, 0) == 255.0f);
}
