#include "cgpip/instances/label_instances.hpp"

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

cv::Mat label_instances(const cv::Mat& mask, InstanceMethod method, const cv::Mat& output) {
  return runtime::label_instances(mask, method, output);
}

}  // namespace cgpip::instances
