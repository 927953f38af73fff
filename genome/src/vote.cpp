#include "cgpip/genome/vote.hpp"

#include "cgpip/functions/ops.hpp"
#include "cgpip/genome/interpreter.hpp"

namespace cgpip {

std::string validate(const Vote& v) {
  const auto n = static_cast<int>(v.members.size());
  if (n < 1 || n > kMaxVoters)
    return "a vote has 1 to " + std::to_string(kMaxVoters) + " members, this one " + std::to_string(n);
  if (v.quorum < 1 || v.quorum > n)
    return "quorum " + std::to_string(v.quorum) + " out of range 1.." + std::to_string(n);
  for (int i = 0; i < n; ++i) {
    const Detector& d = v.members[static_cast<std::size_t>(i)];
    const std::string at = "members[" + std::to_string(i) + "]: ";
    if (n > 1 && !d.binary()) return at + "a mae detector (a filter) makes no mask to vote with";
    if (d.genome.input_count != v.members.front().genome.input_count)
      return at + "reads " + std::to_string(d.genome.input_count) + " planes, members[0] " +
             std::to_string(v.members.front().genome.input_count);
    if (const std::string problem = validate(d.genome); !problem.empty()) return at + problem;
  }
  return {};
}

std::vector<Phenotype> decode(const Vote& v) {
  std::vector<Phenotype> programs;
  programs.reserve(v.members.size());
  for (const Detector& d : v.members) programs.push_back(decode(d.genome));
  return programs;
}

std::vector<cv::Mat> member_masks(const Vote& v, std::span<const Phenotype> programs,
                                  const std::vector<cv::Mat>& planes) {
  CV_Assert(programs.size() == v.members.size());
  std::vector<cv::Mat> masks;
  masks.reserve(programs.size());
  for (std::size_t i = 0; i < programs.size(); ++i)
    masks.push_back(detector_result(v.members[i], run_program(programs[i], planes)));
  return masks;
}

cv::Mat vote_result(const Vote& v, std::span<const Phenotype> programs, const std::vector<cv::Mat>& planes) {
  CV_Assert(programs.size() == v.members.size() && !programs.empty());
  if (v.single()) return detector_result(v.members.front(), run_program(programs.front(), planes));
  return ops::vote(member_masks(v, programs, planes), v.quorum);
}

}  // namespace cgpip
