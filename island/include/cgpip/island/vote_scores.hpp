#pragma once
// How a vote of detectors (genome/vote.hpp) scores on labelled images. A vote has no program of its own for the
// evaluator to run, so it is scored from its masks, exactly as the exported filter makes them.

#include <span>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "cgpip/datasets/dataset.hpp"
#include "cgpip/genome/vote.hpp"
#include "cgpip/island/evaluator.hpp"
#include "cgpip/island/fitness.hpp"

namespace cgpip {

struct VoteOnImages {
  std::vector<cv::Mat> masks;        // one per image, vote_result
  std::vector<Confusion> per_image;  // each mask against its image's target
  Confusion pooled;                  // their sum
};

// The scores of a vote's counts: its polarity is its members', fixed on training, so the fitness is 1 - MCC on any
// images, as held_out_scores_of gives one detector's on held-out images.
Scores scores_of_counts(const Confusion& counts);

// The vote's masks and counts on images with mask targets; programs is decode(vote). The vote must be of Type B.
VoteOnImages vote_on_images(const Vote& vote, std::span<const Phenotype> programs, std::span<const Sample> images);

}  // namespace cgpip
