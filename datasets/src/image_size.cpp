#include "cgpip/datasets/image_size.hpp"

#include <charconv>

namespace cgpip {

std::optional<cv::Size> parse_image_size(std::string_view text) {
  const auto x = text.find_first_of("xX");
  if (x == std::string_view::npos) return std::nullopt;
  // from_chars also takes a leading '-', which the check below rejects with every other value out of range.
  auto number = [](std::string_view part) -> int {
    int v = 0;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    return ec == std::errc() && end == part.data() + part.size() && v >= 1 && v <= 100000 ? v : 0;
  };
  const int w = number(text.substr(0, x)), h = number(text.substr(x + 1));
  if (w == 0 || h == 0) return std::nullopt;
  return cv::Size(w, h);
}

}  // namespace cgpip
