#pragma once
// Blobs of a filter's mask: its 8-connected components of at least a minimum area, largest first. The centroid
// is what the localisers are trained and calibrated on (the simulator's samples are mask centroids); the
// bottom-centre of the box is what icVision's position:o reports (icEvolvedFilterModule writePositionBottle).

#include <vector>

#include <opencv2/core.hpp>

namespace cgpip::robot_bridge {

struct Blob {
  cv::Point2d centroid;     // mean of the pixel centres (pixel (i, j) at (i, j)), as cv::moments gives it
  cv::Point bottom_centre;  // (box.x + box.width / 2, box.y + box.height - 1): the box's lowest row, centred
  cv::Rect box;
  int area = 0;  // pixels
};

// Non-zero pixels of a CV_8UC1 mask are foreground. Ties in area go to the upper-left blob first, so the order
// does not depend on how the components happen to be labelled. Throws std::invalid_argument for another type.
std::vector<Blob> find_blobs(const cv::Mat& mask, int min_area);

}  // namespace cgpip::robot_bridge
