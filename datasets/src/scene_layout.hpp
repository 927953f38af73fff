#pragma once
// Which toys stand where in a demo scene.

#include "scene_noise.hpp"
#include "scene_objects.hpp"

#include <opencv2/core.hpp>

#include <vector>

namespace cgpip::detail {

// 1 or 2 blue cups (the targets), red/green/yellow cups and blocks, and blue distractors that are much smaller or
// thinner than a cup (dice-sized blocks, marbles, a pen), so colour alone does not find the target but colour plus
// size does. Sometimes a block stands in front of a blue cup. Returned in drawing order (far to near).
std::vector<SceneObject> layout_scene(SceneRng& rng, cv::Size size, double unit);

}  // namespace cgpip::detail
