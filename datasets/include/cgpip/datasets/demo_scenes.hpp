#pragma once
// The project's embedded default dataset: toy table scenes drawn from a seed, so nothing has to be shipped.
//
// Each scene shows coloured toy blocks and cups on a textured table (wood, linen or gingham) seen from slightly
// above. The target is "the blue cup" (body, elliptical rim, inside and handle), 1 or 2 per scene. The other toys
// are orange, green and yellow cups and blocks, plus blue distractors much smaller or thinner than a cup (dice-sized
// blocks, marbles, a pen) that are not part of the mask. Positions, sizes, counts, lighting (gain 0.6..1.3, a
// brightness gradient, vignetting, a slight colour cast), sensor noise and occasional partial occlusion vary from
// scene to scene. The mask is drawn from the same geometry as the cups, not thresholded from the image.
// The scenes depend only on the options and on the scene index: the same options give the same pixels and PNG
// bytes. All randomness comes from our own seeded generator (no std:: distributions, which differ between standard
// libraries); only a different libm or OpenCV build could still move a rare pixel by one level.

#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>

namespace cgpip {

struct DemoSceneOptions {
  std::size_t train = 12;
  std::size_t validation = 8;
  cv::Size size{320, 240};
  std::uint64_t seed = 1;
};

// Writes dir/images, dir/masks, dir/validation/images, dir/validation/masks as PNG and dir/README.txt. Scenes
// 0..train-1 are the training set and train..train+validation-1 the validation set; each file is named after its
// scene index (scene_00.png, ...; more digits past 100 scenes), so validation names continue after training ones.
// Old scene_*.png files in those four folders are removed first, so the folder always holds exactly these scenes.
// Returns the number of scenes written. Throws std::invalid_argument for train == 0 or a size below 64x48, and
// std::runtime_error when a file cannot be written.
std::size_t write_demo_scenes(const std::filesystem::path& dir, const DemoSceneOptions& options = {});

struct DemoScene {
  cv::Mat frame;  // BGR CV_8UC3
  cv::Mat mask;   // CV_8UC1, 255 on the visible pixels of the blue cups, 0 elsewhere
};

// Scene `index` of the set that write_demo_scenes(options) writes (options.train and options.validation do not
// change it).
DemoScene render_demo_scene(std::size_t index, const DemoSceneOptions& options);

}  // namespace cgpip
