#include "cgpip/island/vote_scores.hpp"

#include <stdexcept>

namespace cgpip {

Scores scores_of_counts(const Confusion& counts) {
  Scores s;
  s.confusion = counts;
  s.fitness = 1.0 - counts.mcc();
  return s;
}

VoteOnImages vote_on_images(const Vote& vote, std::span<const Phenotype> programs, std::span<const Sample> images) {
  if (!vote.binary()) throw std::invalid_argument("a filter (mae) makes no masks to score by counts");
  VoteOnImages r;
  for (const Sample& s : images) {
    r.masks.push_back(vote_result(vote, programs, s.planes));
    r.per_image.push_back(confusion_of_masks(r.masks.back(), s.target));
    r.pooled += r.per_image.back();
  }
  return r;
}

}  // namespace cgpip
