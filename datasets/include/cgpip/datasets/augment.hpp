#pragma once
// Copies of a training image that change what does not decide the answer. Photometric copies: the same scene under
// other lighting. A robot's camera sees its object
// brighter, darker, with more or less contrast and sensor noise than in the 5 to 20 images it was trained on; a
// program evolved on those images alone learns their exposure too. Training on copies that vary what changes on
// the robot, while the mask stays, teaches the search that these changes do not matter.

#include <cstdint>

#include "cgpip/datasets/dataset.hpp"

namespace cgpip {

struct PhotometricChange {
  double gain = 1.0;         // contrast, about mid grey: v' = gain·(v − 128) + 128 + shift
  double shift = 0.0;        // brightness, in grey levels
  double noise_sigma = 0.0;  // Gaussian sensor noise, in grey levels, drawn per pixel and channel
  std::uint64_t noise_seed = 1;
};

// The sample with `change` applied to its image and its planes made anew from it; the target stays. A colour
// sample (7 planes and a frame) is changed in its 8-bit frame, as a camera would deliver it, then converted as
// frame_to_planes does; any other sample is changed plane by plane, clamped to 0..255. The noise comes from
// cv::RNG seeded with noise_seed, so a copy is the same on every machine. The copy's name is
// "<name>~<suffix>".
Sample photometric_copy(const Sample& sample, const PhotometricChange& change, const std::string& suffix);

// Mirror copies: the same scene seen mirrored. A filter evolved on 4 to 10 images may learn the direction that
// their objects happen to face or their shading happens to fall (a shift one pixel down, a Gabor filter at one
// orientation), which new images do not keep. A copy mirrored with its mask says that direction does not decide.
enum class Mirror : unsigned char { left_right, up_down, both };
inline constexpr int kMirrorKinds = 3;

// The sample mirrored: frame, planes, target and instance labels alike (cv::flip), so every per-pixel plane
// stays that of the mirrored frame. The copy's name is "<name>~<suffix>".
Sample mirrored_copy(const Sample& sample, Mirror mirror, const std::string& suffix);

}  // namespace cgpip
