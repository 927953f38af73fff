#pragma once
// A vote of detectors: several independently evolved detectors, and a pixel is the object where at least
// `quorum` of them mark it. Runs of one search differ most on images they never saw (on magnetic_tile one run
// scores about 0 and the next 0.5), and a pixel vote narrows that spread where no lever of a single search did: at
// one search's budget its worst runs are higher and its runs agree more, on the training halves and on the
// validation images alike (docs/generalisation.md, steps 6 and 7 and "A vote of independent runs").
//
// One detector is the vote of one member with quorum 1, and gives exactly what that detector gives (a Type A
// filter's image included), so that every place that runs a trained detector can take a Vote. A vote of more
// members is of Type B detectors only: it votes on masks. Its file format is genome_json.hpp's version 3.

#include <span>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "cgpip/genome/detector.hpp"
#include "cgpip/genome/phenotype.hpp"

namespace cgpip {

// A file that people share names how many programs a frame runs, so it is bounded.
inline constexpr int kMaxVoters = 16;

struct Vote {
  std::vector<Detector> members;
  int quorum = 1;  // 1..members.size()

  static Vote of(Detector d) { return Vote{{std::move(d)}, 1}; }
  bool single() const { return members.size() == 1; }
  bool binary() const { return members.empty() || members.front().binary(); }
  bool operator==(const Vote&) const = default;
};

// At least half of the members: of the two rules measured on the training halves, the one that scored higher in
// both measurements (docs/generalisation.md).
inline int half_quorum(int members) { return (members + 1) / 2; }

// Empty when the vote can run, else a message naming the problem: no members or more than kMaxVoters, a quorum
// out of range, a Type A member of a vote of several, members reading different numbers of planes, or a member's
// genome out of range.
std::string validate(const Vote& vote);

// The members' programs, decoded once for many frames.
std::vector<Phenotype> decode(const Vote& vote);

// Each member's mask (detector_result) for one frame's planes, in order. programs is decode(vote).
std::vector<cv::Mat> member_masks(const Vote& vote, std::span<const Phenotype> programs,
                                  const std::vector<cv::Mat>& planes);

// What the vote gives for one frame's planes: detector_result of its one member, or ops::vote of its members'
// masks. programs is decode(vote).
cv::Mat vote_result(const Vote& vote, std::span<const Phenotype> programs, const std::vector<cv::Mat>& planes);

}  // namespace cgpip
