#pragma once
// How a Type B program's output becomes a mask: the program's endpoint. The thesis ends every program in one
// global threshold, evolved with it. That constant cannot follow an image that is brighter or darker than the
// training images, nor shading within an image, so the endpoint is a gene of its own: the global threshold, a
// per-image Otsu threshold, or a local adaptive threshold whose block size and offset are genes too. The mask
// rules are those of ops.hpp (binarize, otsu_mask, adaptive_mask), which generated code runs as well.

#include <optional>
#include <string>
#include <string_view>

#include <opencv2/core/mat.hpp>

namespace cgpip {

enum class EndpointKind : unsigned char { global_threshold, otsu, adaptive };
inline constexpr int kEndpointKindCount = 3;

std::string_view to_string(EndpointKind kind);  // "genome-threshold", "otsu", "adaptive"
std::optional<EndpointKind> parse_endpoint_kind(std::string_view name);

struct EndpointGenes {
  static constexpr int kBlockRadiusMax = 63;  // blocks of 3×3 up to 127×127 pixels
  static constexpr int kOffsetMax = 64;
  static constexpr int kInitialBlockRadius = 8;

  EndpointKind kind = EndpointKind::global_threshold;
  int block_radius = kInitialBlockRadius;  // adaptive: the block is (2·block_radius + 1)² pixels, 1..kBlockRadiusMax
  int offset = 0;                          // adaptive: foreground is above the local mean − offset, ±kOffsetMax
  bool operator==(const EndpointGenes&) const = default;
};

// Empty when the genes are in range, else a message naming the bad one.
std::string validate(const EndpointGenes& genes);

// The endpoints a search may choose from, as a set of kinds. thesis() is the global threshold alone: a search
// limited to it draws no endpoint genes at all, so it runs the thesis' algorithm draw for draw.
class EndpointKinds {
 public:
  static constexpr EndpointKinds thesis() { return EndpointKinds(1u); }
  static constexpr EndpointKinds all() { return EndpointKinds((1u << kEndpointKindCount) - 1); }
  // A comma-separated list such as "genome-threshold,otsu,adaptive" ("global" is accepted for the first);
  // nullopt when a name is unknown or the list is empty.
  static std::optional<EndpointKinds> parse(std::string_view list);

  bool contains(EndpointKind k) const { return bits_ & bit(k); }
  int count() const;
  EndpointKind nth(int i) const;  // 0 <= i < count(), in enum order
  bool only_global() const { return bits_ == 1u; }
  std::string to_string() const;
  unsigned bits() const { return bits_; }
  bool operator==(const EndpointKinds&) const = default;

 private:
  explicit constexpr EndpointKinds(unsigned bits) : bits_(bits) {}
  static constexpr unsigned bit(EndpointKind k) { return 1u << static_cast<unsigned>(k); }
  unsigned bits_;
};

// The mask (CV_8UC1, object 255) of a program output (CV_32FC1) under an endpoint; `threshold` is the genome's,
// read by the global threshold only. `inverted`: the object is the complement.
cv::Mat endpoint_mask(const cv::Mat& output, const EndpointGenes& genes, double threshold, bool inverted);

}  // namespace cgpip
