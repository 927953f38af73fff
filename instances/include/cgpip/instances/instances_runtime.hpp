#pragma once
// The one implementation of label_instances, header-only so that it can travel with an exported filter: `cgpip
// export --instances` writes this file byte for byte next to the generated code as cgpip_instances.hpp, as it
// writes functions/ops.hpp as cgpip_ops.hpp, and cgpip::instances::label_instances (label_instances.hpp) calls the
// very same inline code. An exported filter therefore labels its objects exactly as `cgpip apply --instances` does,
// without linking cgpip.
//
// Deliberately self-contained: it depends only on OpenCV (core + imgproc) and the standard library.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace cgpip::instances {

enum class InstanceMethod { components, watershed };

// The largest mask label_instances accepts and the largest label image read_instance_labels decodes. 64 Mpixel is
// far beyond any microscope tile or camera frame cgpip sees, and it bounds the labels (at most a quarter of the
// pixels are separate 8-connected components: 16 M, well inside CV_32S) and the work of matching them.
inline constexpr std::int64_t kMaxInstancePixels = std::int64_t{64} << 20;

// The watershed's marker rule: a marker is a regional maximum of the mask's Euclidean distance transform whose
// dynamic is at least this many pixels (the h-maxima transform, Soille's "Morphological Image Analysis", the rule
// behind ImageJ's "Find Maxima" prominence). Two touching disks of radius r whose centres are d apart have a neck of
// half-width sqrt(r^2 - d^2/4); they split when the neck is at least 2 pixels narrower than the smaller radius. A
// fixed fraction of the maximum would instead fail on a small nucleus touching a large one, and 2 pixels is above
// the sub-pixel ripples that the pixel grid puts on the distance of a round or elongated blob's ridge.
inline constexpr float kMarkerDynamic = 2.0f;

// A namespace of its own, so that the library's out-of-line cgpip::instances::label_instances can be the one name
// cgpip's own code calls and still be this code.
namespace runtime {

namespace detail {

// The 8 neighbours of a pixel as (dy, dx); the first four come before it in raster order.
inline constexpr int kDy[8] = {-1, -1, -1, 0, 0, 1, 1, 1};
inline constexpr int kDx[8] = {-1, 0, 1, -1, 1, -1, 0, 1};

// The morphological reconstruction by dilation of `marker` under `limit`, on the mask's pixels only (the
// propagation never crosses the background, so each connected component is reconstructed on its own). Vincent's
// hybrid algorithm (a raster and an anti-raster sweep, then a queue for what the sweeps could not reach): linear in
// the pixels for the shapes of cells, where plain iterated dilation would cost one pass per pixel of radius.
inline void reconstruct_by_dilation(cv::Mat& marker, const cv::Mat& limit, const cv::Mat& mask) {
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

// The markers: the h-maxima of the distance transform (kMarkerDynamic says why), one label per connected plateau,
// numbered in raster order.
inline cv::Mat distance_markers(const cv::Mat& mask, const cv::Mat& distance) {
  cv::Mat reconstructed;
  cv::subtract(distance, cv::Scalar(kMarkerDynamic), reconstructed);
  reconstruct_by_dilation(reconstructed, distance, mask);
  // The dome (distance - reconstruction) reaches the full dynamic exactly on the tops of the kept maxima; the
  // reconstruction only ever copies values, so the tolerance only absorbs the one subtraction's rounding.
  cv::Mat dome = distance - reconstructed;
  cv::Mat tops = (dome >= kMarkerDynamic - 1e-3f) & mask;
  cv::Mat markers;
  cv::connectedComponents(tops, markers, 8, CV_32S);
  return markers;
}

// Meyer's flooding from the markers over `relief`, restricted to the mask: the lowest pixel next to a labelled one
// is labelled next, by that neighbour. The queue's order breaks ties by arrival, so the result is deterministic.
inline void flood(cv::Mat& labels, const cv::Mat& relief, const cv::Mat& mask) {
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

inline cv::Mat relief_of(const cv::Mat& distance, const cv::Mat& output) {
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

}  // namespace detail

// CV_32SC1 labels of the same size: 0 for background, 1..n for the instances, numbered in raster order of each
// instance's first marker (components: its first pixel), so the same mask always gives the same labels.
//
// mask: CV_8UC1, any non-zero pixel is object; at most kMaxInstancePixels pixels.
// components: cv::connectedComponents with 8-connectivity (a diagonal step stays in the object, as the watershed's
//   flooding also steps).
// watershed: markers by the rule of kMarkerDynamic, computed per connected component (the reconstruction never
//   crosses the background, so a blob too small to have a peak of dynamic 2 still has its top as its one marker).
//   The markers are then flooded in order of a relief, restricted to the mask: over the inverted distance
//   transform when `output` is empty, so blobs split along their necks; over the inverted `output` when given, so
//   that a program whose output dips between touching nuclei splits them where it dips. `output` is CV_8UC1 or
//   CV_32FC1 of the mask's size, higher meaning more inside an object (a caller whose detector is inverted negates
//   it first); its non-finite values are flooded last. Ties flood first-come-first-served, so a plateau is shared
//   by distance. Every mask pixel ends in exactly one instance: there are no watershed lines and nothing is
//   dropped, so the union of the instances is the mask and the two methods differ only in how they split it.
//   The flooding is cgpip's own priority flood, not cv::watershed, which needs a CV_8UC3 image and floods on the
//   difference between neighbouring pixels (a gradient) rather than on the relief itself, and leaves -1 lines.
//
// Throws std::invalid_argument, naming the cause, for an empty mask, a mask that is not CV_8UC1 or is too large, or
// an `output` of another size or type.
inline cv::Mat label_instances(const cv::Mat& mask, InstanceMethod method, const cv::Mat& output = {}) {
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
  labels = detail::distance_markers(object, distance);
  detail::flood(labels, detail::relief_of(distance, output), object);
  return labels;
}

}  // namespace runtime

}  // namespace cgpip::instances
