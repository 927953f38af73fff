#include "cgpip/robot_bridge/blobs.hpp"

#include <algorithm>
#include <stdexcept>
#include <tuple>

#include <opencv2/imgproc.hpp>

namespace cgpip::robot_bridge {

std::vector<Blob> find_blobs(const cv::Mat& mask, int min_area) {
  if (mask.type() != CV_8UC1) throw std::invalid_argument("find_blobs needs a CV_8UC1 mask");
  std::vector<Blob> blobs;
  if (mask.empty()) return blobs;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask != 0, labels, stats, centroids, 8, CV_32S);
  for (int i = 1; i < n; ++i) {  // label 0 is the background
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < min_area) continue;
    Blob b;
    b.area = area;
    b.box = {stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP), stats.at<int>(i, cv::CC_STAT_WIDTH),
             stats.at<int>(i, cv::CC_STAT_HEIGHT)};
    b.centroid = {centroids.at<double>(i, 0), centroids.at<double>(i, 1)};
    b.bottom_centre = {b.box.x + b.box.width / 2, b.box.y + b.box.height - 1};
    blobs.push_back(b);
  }
  std::sort(blobs.begin(), blobs.end(), [](const Blob& a, const Blob& b) {
    return std::make_tuple(-a.area, a.box.y, a.box.x) < std::make_tuple(-b.area, b.box.y, b.box.x);
  });
  return blobs;
}

}  // namespace cgpip::robot_bridge
