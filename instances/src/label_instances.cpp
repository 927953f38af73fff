#include "cgpip/instances/label_instances.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace cgpip::instances {

std::string_view to_string(InstanceMethod method) {
  switch (method) {
    case InstanceMethod::components:
      return "components";
    case InstanceMethod::watershed:
      return "watershed";
  }
  return "unknown";
}

std::optional<InstanceMethod> parse_instance_method(std::string_view name) {
  if (name == "components") return InstanceMethod::components;
  if (name == "watershed") return InstanceMethod::watershed;
  return std::nullopt;
}

namespace {

// The 8 neighbours of a pixel as (dy, dx); the first four come before it in raster order.
constexpr int kDy[8] = {-1, -1, -1, 0, 0, 1, 1, 1};
constexpr int kDx[8] = {-1, 0, 1, -1, 1, -1, 0, 1};

// The morphological reconstruction by dilation of `marker` under `limit`, on the mask's pixels only (the
// propagation never crosses the background, so each connected component is reconstructed on its own). Vincent's
// hybrid algorithm (a raster and an anti-raster sweep, then a queue for what the sweeps could not reach): linear in
// the pixels for the shapes of cells, where plain iterated dilation would cost one pass per pixel of radius.
void reconstruct_by_dilation(cv::Mat& marker, const cv::Mat& limit, const cv::Mat& mask) {
  const int rows = mask.rows, cols = mask.cols;
  auto inside = [&](int y, int x) { return y >= 0 && y < rows && x >= 0 && x < cols && mask.at<uchar>(y, x) != 0; };
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      if (!mask.at<uchar>(y, x)) continue;
      float v = marker.at<float>(y, x);
      for (int k = 0; k < 4; ++k) {
        if (inside(y + kDy[k], x + kDx[k])) v = std::max(v, marker.at<float>(y + kDy[k], x + kDx[k]));
      }
      marker.at<float>(y, x) = std::min(v, limit.at<float>(y, x));
    }
  }
  std::queue<std::pair<int, int>> fifo;
  for (int y = rows - 1; y >= 0; --y) {
    for (int x = cols - 1; x >= 0; --x) {
      if (!mask.at<uchar>(y, x)) continue;
      float v = marker.at<float>(y, x);
      for (int k = 4; k < 8; ++k) {
        if (inside(y + kDy[k], x + kDx[k])) v = std::max(v, marker.at<float>(y + kDy[k], x + kDx[k]));
      }
      v = std::min(v, limit.at<float>(y, x));
      marker.at<float>(y, x) = v;
      for (int k = 4; k < 8; ++k) {
        const int ny = y + kDy[k], nx = x + kDx[k];
        if (inside(ny, nx) && marker.at<float>(ny, nx) < v && marker.at<float>(ny, nx) < limit.at<float>(ny, nx)) {
          fifo.emplace(y, x);
          break;
        }
      }
    }
  }
  while (!fifo.empty()) {
    const auto [y, x] = fifo.front();
    fifo.pop();
    const float v = marker.at<float>(y, x);
    for (int k = 0; k < 8; ++k) {
      const int ny = y + kDy[k], nx = x + kDx[k];
      if (!inside(ny, nx)) continue;
      float& w = marker.at<float>(ny, nx);
      const float lim = limit.at<float>(ny, nx);
      if (w < v && w != lim) {
        w = std::min(v, lim);
        fifo.emplace(ny, nx);
      }
    }
  }
}

// The markers: the h-maxima of the distance transform (label_instances.hpp says why), one label per connected
// plateau, numbered in raster order.
cv::Mat distance_markers(const cv::Mat& mask, const cv::Mat& distance, int& count) {
  cv::Mat reconstructed;
  cv::subtract(distance, cv::Scalar(kMarkerDynamic), reconstructed);
  reconstruct_by_dilation(reconstructed, distance, mask);
  // The dome (distance - reconstruction) reaches the full dynamic exactly on the tops of the kept maxima; the
  // reconstruction only ever copies values, so the tolerance only absorbs the one subtraction's rounding.
  cv::Mat dome = distance - reconstructed;
  cv::Mat tops = (dome >= kMarkerDynamic - 1e-3f) & mask;
  cv::Mat markers;
  count = cv::connectedComponents(tops, markers, 8, CV_32S) - 1;
  return markers;
}

// Meyer's flooding from the markers over `relief`, restricted to the mask: the lowest pixel next to a labelled one
// is labelled next, by that neighbour. The queue's order breaks ties by arrival, so the result is deterministic.
void flood(cv::Mat& labels, const cv::Mat& relief, const cv::Mat& mask) {
  const int rows = mask.rows, cols = mask.cols;
  using Entry = std::tuple<float, std::uint64_t, int>;  // level, arrival, pixel index
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  std::uint64_t arrival = 0;
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      if (labels.at<int>(y, x) > 0) queue.emplace(relief.at<float>(y, x), arrival++, y * cols + x);
    }
  }
  while (!queue.empty()) {
    const auto [level, order, index] = queue.top();
    queue.pop();
    const int y = index / cols, x = index % cols;
    const int label = labels.at<int>(y, x);
    for (int k = 0; k < 8; ++k) {
      const int ny = y + kDy[k], nx = x + kDx[k];
      if (ny < 0 || ny >= rows || nx < 0 || nx >= cols) continue;
      if (!mask.at<uchar>(ny, nx) || labels.at<int>(ny, nx) != 0) continue;
      labels.at<int>(ny, nx) = label;
      // Never below the level already reached: water that has risen over a pass does not run back down.
      queue.emplace(std::max(level, relief.at<float>(ny, nx)), arrival++, ny * cols + nx);
    }
  }
}

cv::Mat relief_of(const cv::Mat& distance, const cv::Mat& output) {
  cv::Mat relief;
  if (output.empty()) {
    relief = -distance;
    return relief;
  }
  output.convertTo(relief, CV_32F, -1.0);
  for (int y = 0; y < relief.rows; ++y) {
    for (float* p = relief.ptr<float>(y); p != relief.ptr<float>(y) + relief.cols; ++p) {
      if (std::isnan(*p)) *p = std::numeric_limits<float>::infinity();
    }
  }
  return relief;
}

}  // namespace

cv::Mat label_instances(const cv::Mat& mask, InstanceMethod method, const cv::Mat& output) {
  if (mask.empty()) throw std::invalid_argument("label_instances: the mask is empty");
  if (mask.type() != CV_8UC1) {
    throw std::invalid_argument("label_instances: the mask must be CV_8UC1 (one channel of 8 bit), not " +
                                cv::typeToString(mask.type()));
  }
  if (std::int64_t(mask.total()) > kMaxInstancePixels) {
    throw std::invalid_argument("label_instances: the mask has " + std::to_string(mask.total()) +
                                " pixels, more than the " + std::to_string(kMaxInstancePixels) + " allowed");
  }
  if (!output.empty()) {
    if (output.size() != mask.size()) {
      throw std::invalid_argument("label_instances: the output is " + std::to_string(output.cols) + "x" +
                                  std::to_string(output.rows) + " but the mask is " + std::to_string(mask.cols) + "x" +
                                  std::to_string(mask.rows));
    }
    if (output.type() != CV_8UC1 && output.type() != CV_32FC1) {
      throw std::invalid_argument("label_instances: the output must be CV_8UC1 or CV_32FC1, not " +
                                  cv::typeToString(output.type()));
    }
  }
  const cv::Mat object = mask != 0;
  cv::Mat labels;
  if (method == InstanceMethod::components) {
    cv::connectedComponents(object, labels, 8, CV_32S);
    return labels;
  }
  if (method != InstanceMethod::watershed) throw std::invalid_argument("label_instances: unknown method");
  cv::Mat distance;
  cv::distanceTransform(object, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  int markers = 0;
  labels = distance_markers(object, distance, markers);
  flood(labels, relief_of(distance, output), object);
  return labels;
}

}  // namespace cgpip::instances
