// detect IMAGE MASK: the exported filter's mask of one image, written as PNG.
#include <cstdio>

#include <opencv2/imgcodecs.hpp>

#include "cgpip_plugin_check.hpp"
#include FILTER_HEADER

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: detect IMAGE MASK\n");
    return 2;
  }
  const cv::Mat frame = cv::imread(argv[1], cv::IMREAD_COLOR);
  if (frame.empty()) {
    std::fprintf(stderr, "detect: cannot read %s\n", argv[1]);
    return 1;
  }
  return cv::imwrite(argv[2], FILTER_CLASS::apply(frame)) ? 0 : 1;
}
