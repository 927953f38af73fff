#pragma once
// Samples made from the demo scene generator: frame, 7 planes and exact mask.

#include <string>
#include <vector>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/datasets/demo_scenes.hpp"
#include "cgpip/datasets/planes.hpp"

namespace cgpip::test {

// Demo scenes first .. first + count - 1 at `size`, named "scene<k>".
inline std::vector<Sample> demo_samples(std::size_t first, std::size_t count, cv::Size size) {
  std::vector<Sample> samples;
  DemoSceneOptions o;
  o.size = size;
  for (std::size_t i = first; i < first + count; ++i) {
    const DemoScene scene = render_demo_scene(i, o);
    Sample s;
    s.name = "scene" + std::to_string(i);
    s.frame = scene.frame;
    s.planes = frame_to_planes(scene.frame);
    s.target = scene.mask;
    samples.push_back(std::move(s));
  }
  return samples;
}

// A small Type B dataset of demo scenes at 64x48: `train` scenes from `first`, then `validation` scenes.
inline Dataset demo_dataset(std::size_t first = 0, std::size_t train = 3, std::size_t validation = 2) {
  Dataset d;
  d.name = "demo";
  d.kind = TargetKind::mask;
  d.train = demo_samples(first, train, {64, 48});
  d.validation = demo_samples(first + train, validation, {64, 48});
  return d;
}

}  // namespace cgpip::test
