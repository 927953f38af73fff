#include "cgpip/genome/endpoint.hpp"

#include <array>

#include "cgpip/functions/ops.hpp"

namespace cgpip {

namespace {

constexpr std::array<std::string_view, kEndpointKindCount> kNames = {"genome-threshold", "otsu", "adaptive"};

}  // namespace

std::string_view to_string(EndpointKind kind) { return kNames[static_cast<std::size_t>(kind)]; }

std::optional<EndpointKind> parse_endpoint_kind(std::string_view name) {
  if (name == "global") return EndpointKind::global_threshold;
  for (std::size_t i = 0; i < kNames.size(); ++i)
    if (name == kNames[i]) return static_cast<EndpointKind>(i);
  return std::nullopt;
}

std::string validate(const EndpointGenes& g) {
  if (static_cast<unsigned>(g.kind) >= kEndpointKindCount) return "endpoint kind is unknown";
  if (g.block_radius < 1 || g.block_radius > EndpointGenes::kBlockRadiusMax)
    return "endpoint block_radius = " + std::to_string(g.block_radius) + " is outside 1.." +
           std::to_string(EndpointGenes::kBlockRadiusMax);
  if (g.offset < -EndpointGenes::kOffsetMax || g.offset > EndpointGenes::kOffsetMax)
    return "endpoint offset = " + std::to_string(g.offset) + " is outside " +
           std::to_string(-EndpointGenes::kOffsetMax) + ".." + std::to_string(EndpointGenes::kOffsetMax);
  return {};
}

std::optional<EndpointKinds> EndpointKinds::parse(std::string_view list) {
  unsigned bits = 0;
  for (;;) {
    const std::size_t comma = list.find(',');
    const std::optional<EndpointKind> k = parse_endpoint_kind(list.substr(0, comma));
    if (!k) return std::nullopt;  // also an empty name, as in "otsu," or ""
    bits |= bit(*k);
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  if (bits == 0) return std::nullopt;
  return EndpointKinds(bits);
}

int EndpointKinds::count() const {
  int n = 0;
  for (int k = 0; k < kEndpointKindCount; ++k) n += (bits_ >> k) & 1u;
  return n;
}

EndpointKind EndpointKinds::nth(int i) const {
  for (int k = 0; k < kEndpointKindCount; ++k)
    if ((bits_ >> k) & 1u && i-- == 0) return static_cast<EndpointKind>(k);
  return EndpointKind::global_threshold;
}

std::string EndpointKinds::to_string() const {
  std::string s;
  for (int k = 0; k < kEndpointKindCount; ++k)
    if ((bits_ >> k) & 1u) {
      if (!s.empty()) s += ',';
      s += kNames[static_cast<std::size_t>(k)];
    }
  return s;
}

cv::Mat endpoint_mask(const cv::Mat& output, const EndpointGenes& genes, double threshold, bool inverted) {
  switch (genes.kind) {
    case EndpointKind::otsu:
      return ops::otsu_mask(output, inverted);
    case EndpointKind::adaptive:
      return ops::adaptive_mask(output, genes.block_radius, genes.offset, inverted);
    case EndpointKind::global_threshold:
      break;
  }
  return ops::binarize(output, threshold, inverted);
}

}  // namespace cgpip
