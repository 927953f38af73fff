#pragma once
// The table top of the demo scenes.

#include "scene_noise.hpp"

#include <opencv2/core.hpp>

namespace cgpip::detail {

// A wood, linen or gingham table top filling the frame, CV_32FC3 BGR in 0..255. The texture shrinks towards the
// top of the image, as a table seen from slightly above does. unit = image scale relative to 320x240.
cv::Mat render_table(SceneRng& rng, cv::Size size, double unit);

}  // namespace cgpip::detail
