#pragma once
// Frames the export tests run generated code on, none of them used to train the evolved test genomes:
// demo scenes from further along the scene sequence, and Weizmann horse photos at their odd native sizes.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/datasets/demo_scenes.hpp"
#include "cgpip/datasets/planes.hpp"
#include "support/demo_samples.hpp"

namespace cgpip::test {

struct TestFrame {
  std::string name;
  cv::Mat frame;  // CV_8UC3
};

inline std::vector<TestFrame> unseen_frames() {
  std::vector<TestFrame> frames;
  for (const std::size_t i : {40, 41}) {
    DemoSceneOptions o;
    o.size = {160, 120};
    frames.push_back({"scene" + std::to_string(i), render_demo_scene(i, o).frame});
  }
  const std::filesystem::path horses =
      std::filesystem::path(CGPIP_SHARED_DIR) / "datasets" / "weizmann_horse" / "images";
  for (const char* name : {"horse016.png", "horse010.png"}) {
    const cv::Mat f = cv::imread((horses / name).string(), cv::IMREAD_COLOR);
    if (!f.empty()) frames.push_back({name, f});
  }
  return frames;
}

// Training samples for the evolved test genomes: the first demo scenes, small.
inline std::vector<Sample> demo_training(std::size_t count, cv::Size size) { return demo_samples(0, count, size); }

}  // namespace cgpip::test
