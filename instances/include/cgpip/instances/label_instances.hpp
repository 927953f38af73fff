#pragma once
// From a mask to object instances: the optional instance endpoint of a segmenting program. A mask says which pixels
// are object; counting cells or nuclei needs to know which pixels are the same object, and the union mask of
// touching nuclei is one blob. Two ways, as Kartezio offers for cells (docs/references.md): connected components,
// and a marker-controlled watershed that splits touching blobs at their necks.
//
// The method, the bounds and the labelling itself live in instances_runtime.hpp, header-only, because exported
// filters carry that file as their own copy of it (`cgpip export --instances`).

#include <optional>
#include <string_view>

#include <opencv2/core/mat.hpp>

#include "cgpip/instances/instances_runtime.hpp"

namespace cgpip::instances {

std::string_view to_string(InstanceMethod method);
// "components" or "watershed"; nullopt for anything else.
std::optional<InstanceMethod> parse_instance_method(std::string_view name);

// runtime::label_instances (instances_runtime.hpp says what it computes and what it refuses): CV_32SC1 labels, 0 for
// background, 1..n for the instances. Out of line so that cgpip's own callers compile the labelling once.
cv::Mat label_instances(const cv::Mat& mask, InstanceMethod method, const cv::Mat& output = {});

}  // namespace cgpip::instances
