// Blobs against a direct reference: a flood fill written out here, on synthetic masks.
#include <algorithm>
#include <random>
#include <vector>

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "cgpip/robot_bridge/blobs.hpp"

using cgpip::robot_bridge::Blob;
using cgpip::robot_bridge::find_blobs;

namespace {

// 8-connected flood fill with an explicit stack: slow, obviously right.
std::vector<Blob> reference_blobs(const cv::Mat& mask, int min_area) {
  cv::Mat seen = cv::Mat::zeros(mask.size(), CV_8UC1);
  std::vector<Blob> out;
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      if (!mask.at<uchar>(y, x) || seen.at<uchar>(y, x)) continue;
      std::vector<cv::Point> stack{{x, y}}, pixels;
      seen.at<uchar>(y, x) = 1;
      while (!stack.empty()) {
        const cv::Point p = stack.back();
        stack.pop_back();
        pixels.push_back(p);
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const cv::Point q(p.x + dx, p.y + dy);
            if (q.x < 0 || q.y < 0 || q.x >= mask.cols || q.y >= mask.rows) continue;
            if (!mask.at<uchar>(q) || seen.at<uchar>(q)) continue;
            seen.at<uchar>(q) = 1;
            stack.push_back(q);
          }
      }
      if (static_cast<int>(pixels.size()) < min_area) continue;
      Blob b;
      b.area = static_cast<int>(pixels.size());
      double sx = 0, sy = 0;
      int x0 = mask.cols, y0 = mask.rows, x1 = -1, y1 = -1;
      for (const auto& p : pixels) {
        sx += p.x;
        sy += p.y;
        x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
      }
      b.centroid = {sx / b.area, sy / b.area};
      b.box = {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
      b.bottom_centre = {x0 + b.box.width / 2, y1};
      out.push_back(b);
    }
  std::sort(out.begin(), out.end(), [](const Blob& a, const Blob& b) {
    return std::make_tuple(-a.area, a.box.y, a.box.x) < std::make_tuple(-b.area, b.box.y, b.box.x);
  });
  return out;
}

void check_same(const std::vector<Blob>& got, const std::vector<Blob>& want) {
  REQUIRE(got.size() == want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    CHECK(got[i].area == want[i].area);
    CHECK(got[i].box == want[i].box);
    CHECK(got[i].bottom_centre == want[i].bottom_centre);
    CHECK(got[i].centroid.x == Approx(want[i].centroid.x).margin(1e-9));
    CHECK(got[i].centroid.y == Approx(want[i].centroid.y).margin(1e-9));
  }
}

}  // namespace

TEST_CASE("bridge blobs: shapes, largest first, minimum area, diagonal connectivity", "[bridge][blobs]") {
  cv::Mat m = cv::Mat::zeros(120, 160, CV_8UC1);
  cv::circle(m, {40, 40}, 15, 255, cv::FILLED);                           // the largest
  cv::rectangle(m, cv::Rect(100, 20, 20, 10), 200, cv::FILLED);           // any non-zero value is foreground
  cv::rectangle(m, cv::Rect(100, 80, 3, 3), 255, cv::FILLED);             // 9 pixels: below a min area of 10
  m.at<uchar>(60, 60) = m.at<uchar>(61, 61) = m.at<uchar>(62, 62) = 255;  // a diagonal line: one blob
  const auto blobs = find_blobs(m, 3);
  check_same(blobs, reference_blobs(m, 3));
  REQUIRE(blobs.size() == 4);
  CHECK(blobs[0].centroid.x == Approx(40).margin(1e-9));
  CHECK(blobs[0].centroid.y == Approx(40).margin(1e-9));
  CHECK(blobs[1].box == cv::Rect(100, 20, 20, 10));
  CHECK(blobs[1].bottom_centre == cv::Point(110, 29));
  CHECK(blobs.back().area == 3);
  CHECK(find_blobs(m, 10).size() == 2);
  CHECK(find_blobs(cv::Mat::zeros(10, 10, CV_8UC1), 1).empty());
  CHECK_THROWS_AS(find_blobs(cv::Mat::zeros(10, 10, CV_32FC1), 1), std::invalid_argument);
}

TEST_CASE("bridge blobs: random masks agree with a flood fill", "[bridge][blobs]") {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    cv::Mat noise(60 + trial, 80, CV_8UC1);
    cv::randu(noise, 0, 256);
    cv::Mat m = noise > 170;  // dense enough for big, ragged components
    const int min_area = static_cast<int>(rng() % 8) + 1;
    check_same(find_blobs(m, min_area), reference_blobs(m, min_area));
  }
}
