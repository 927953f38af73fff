#pragma once
// From a mask to object instances: the optional instance endpoint of a segmenting program. A mask says which pixels
// are object; counting cells or nuclei needs to know which pixels are the same object, and the union mask of
// touching nuclei is one blob. Two ways, as Kartezio offers for cells (docs/references.md): connected components,
// and a marker-controlled watershed that splits touching blobs at their necks.

#include <cstdint>
#include <optional>
#include <string_view>

#include <opencv2/core/mat.hpp>

namespace cgpip::instances {

enum class InstanceMethod { components, watershed };

std::string_view to_string(InstanceMethod method);
// "components" or "watershed"; nullopt for anything else.
std::optional<InstanceMethod> parse_instance_method(std::string_view name);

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

// CV_32SC1 labels of the same size: 0 for background, 1..n for the instances, numbered in raster order of each
// instance's first marker (components: its first pixel), so the same mask always gives the same labels.
//
// mask: CV_8UC1, any non-zero pixel is object; at most kMaxInstancePixels pixels.
// components: cv::connectedComponents with 8-connectivity (a diagonal step stays in the object, as the watershed's
//   flooding also steps).
// watershed: markers by the rule above, computed per connected component (the reconstruction never crosses the
//   background, so a blob too small to have a peak of dynamic 2 still has its top as its one marker). The markers
//   are then flooded in order of a relief, restricted to the mask: over the inverted distance transform when
//   `output` is empty, so blobs split along their necks; over the inverted `output` when given, so that a program
//   whose output dips between touching nuclei splits them where it dips. `output` is CV_8UC1 or CV_32FC1 of the
//   mask's size, higher meaning more inside an object (a caller whose detector is inverted negates it first); its
//   non-finite values are flooded last. Ties flood first-come-first-served, so a plateau is shared by distance.
//   Every mask pixel ends in exactly one instance: there are no watershed lines and nothing is dropped, so the
//   union of the instances is the mask and the two methods differ only in how they split it.
//   The flooding is cgpip's own priority flood, not cv::watershed, which needs a CV_8UC3 image and floods on the
//   difference between neighbouring pixels (a gradient) rather than on the relief itself, and leaves -1 lines.
//
// Throws std::invalid_argument, naming the cause, for an empty mask, a mask that is not CV_8UC1 or is too large, or
// an `output` of another size or type.
cv::Mat label_instances(const cv::Mat& mask, InstanceMethod method, const cv::Mat& output = {});

}  // namespace cgpip::instances
