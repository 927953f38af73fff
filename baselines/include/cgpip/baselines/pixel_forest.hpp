#pragma once
// A per-pixel random forest on the input planes: the machine-learning baseline that sees each pixel's
// colour values together but no neighbourhood, so it shows what CGP-IP's spatial operators add.

#include <cstddef>
#include <cstdint>
#include <span>

#include <opencv2/core/mat.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/island/fitness.hpp"

namespace cv::ml {
class RTrees;
}

namespace cgpip {

struct PixelForestOptions {
  int trees = 50;
  int max_depth = 12;
  int min_sample_count = 10;
  // Training pixels drawn per class (fg, bg), uniformly without replacement; a class with fewer pixels gives
  // all of them. Balancing the classes keeps small objects from being drowned by the background.
  std::size_t samples_per_class = 20000;
  std::uint64_t seed = 1;  // the same seed and data give the same forest
};

class PixelForest {
 public:
  // Throws std::invalid_argument when the training images have no foreground or no background pixels,
  // differ in plane count, or the options ask for no trees or no pixels.
  static PixelForest fit(std::span<const Sample> training, const PixelForestOptions& options = {});

  cv::Mat probability(const Sample& s) const;  // CV_32FC1 in [0,1]: the forest's foreground estimate per pixel
  cv::Mat mask(const Sample& s) const;         // CV_8UC1 0/255: probability > threshold()
  Confusion score(std::span<const Sample> samples) const;
  // Chosen on the training images (grid 0.01..0.99) for the best training MCC over all their pixels, which
  // undoes the prior shift of the balanced sample.
  double threshold() const { return threshold_; }
  const Confusion& training() const { return training_; }

 private:
  PixelForest() = default;

  cv::Ptr<cv::ml::RTrees> forest_;
  std::size_t planes_ = 0;
  double threshold_ = 0.5;
  Confusion training_;
};

}  // namespace cgpip
