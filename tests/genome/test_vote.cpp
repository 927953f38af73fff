// A vote of detectors (vote.hpp), its mask rule (ops::vote) and its file format (genome_json.hpp, version 3).

#include <catch2/catch.hpp>

#include "support/error_message.hpp"

#include <opencv2/core.hpp>

#include "cgpip/functions/ops.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/genome/vote.hpp"

using namespace cgpip;
using nlohmann::json;

namespace {

Detector random_detector(std::uint64_t seed, FitnessType type = FitnessType::mcc, int inputs = 3) {
  Rng rng(seed);
  Detector d;
  d.genome = random_genome(20, inputs, rng, type == FitnessType::mcc ? EndpointKinds::all() : EndpointKinds::thesis());
  d.genome.threshold = 60.0 + 10.0 * static_cast<double>(seed % 7);
  d.fitness_type = type;
  d.inverted = type == FitnessType::mcc && seed % 3 == 0;
  return d;
}

Vote random_vote(int members, int quorum) {
  Vote v;
  for (int i = 0; i < members; ++i) v.members.push_back(random_detector(100 + static_cast<std::uint64_t>(i)));
  v.quorum = quorum;
  return v;
}

std::vector<cv::Mat> random_planes(int count, std::uint64_t seed) {
  cv::RNG rng(seed);
  std::vector<cv::Mat> planes;
  for (int k = 0; k < count; ++k) {
    cv::Mat p(24, 32, CV_32FC1);
    rng.fill(p, cv::RNG::UNIFORM, 0.0, 255.0);
    planes.push_back(p);
  }
  return planes;
}

std::string vote_error_of(const json& j) {
  return test::error_message<GenomeFormatError>([&] { vote_from_json(j); });
}

}  // namespace

TEST_CASE("ops::vote marks a pixel where at least the quorum of masks mark it, counted pixel by pixel") {
  cv::RNG rng(7);
  std::vector<cv::Mat> masks;
  for (int i = 0; i < 5; ++i) {
    cv::Mat m(17, 23, CV_8UC1);
    rng.fill(m, cv::RNG::UNIFORM, 0, 2);
    masks.push_back(m * 255);
  }
  for (int quorum = 0; quorum <= 6; ++quorum) {
    const cv::Mat voted = ops::vote(masks, quorum);
    REQUIRE(voted.type() == CV_8UC1);
    int differing = 0, marked = 0;
    for (int y = 0; y < voted.rows; ++y)
      for (int x = 0; x < voted.cols; ++x) {
        int count = 0;
        for (const cv::Mat& m : masks) count += m.at<unsigned char>(y, x) == 255;
        const unsigned char want = count >= quorum ? 255 : 0;
        differing += voted.at<unsigned char>(y, x) != want;
        marked += want == 255;
      }
    CHECK(differing == 0);
    if (quorum == 0) CHECK(marked == voted.rows * voted.cols);
    if (quorum == 6) CHECK(marked == 0);
  }
}

TEST_CASE("a vote of one gives exactly what its detector gives, a filter's image included") {
  const std::vector<cv::Mat> planes = random_planes(3, 1);
  for (const FitnessType type : {FitnessType::mcc, FitnessType::mae}) {
    const Detector d = random_detector(5, type);
    const Vote v = Vote::of(d);
    REQUIRE(validate(v).empty());
    const cv::Mat want = detector_result(d, run_program(decode(d.genome), planes));
    const cv::Mat got = vote_result(v, decode(v), planes);
    REQUIRE(got.type() == want.type());
    CHECK(cv::countNonZero(got != want) == 0);
  }
}

TEST_CASE("a vote of several runs each member's detector and votes on their masks") {
  const Vote v = random_vote(4, 2);
  REQUIRE(validate(v).empty());
  const std::vector<cv::Mat> planes = random_planes(3, 2);
  std::vector<cv::Mat> masks;
  for (const Detector& d : v.members) masks.push_back(detector_result(d, run_program(decode(d.genome), planes)));
  const cv::Mat got = vote_result(v, decode(v), planes);
  CHECK(cv::countNonZero(got != ops::vote(masks, 2)) == 0);
  // The quorum matters: a higher one marks a subset.
  Vote strict = v;
  strict.quorum = 4;
  const cv::Mat fewer = vote_result(strict, decode(strict), planes);
  CHECK(cv::countNonZero(fewer & ~got) == 0);
}

TEST_CASE("validate names what makes a vote unable to run") {
  CHECK(validate(Vote{}).find("1 to 16 members") != std::string::npos);
  CHECK(validate(random_vote(3, 0)).find("quorum 0 out of range 1..3") != std::string::npos);
  CHECK(validate(random_vote(3, 4)).find("quorum 4") != std::string::npos);
  CHECK(validate(random_vote(17, 9)).find("this one 17") != std::string::npos);
  Vote filter = random_vote(2, 1);
  filter.members[1] = random_detector(9, FitnessType::mae);
  CHECK(validate(filter).find("members[1]: a mae detector") != std::string::npos);
  Vote planes = random_vote(2, 1);
  planes.members[1] = random_detector(9, FitnessType::mcc, 7);
  CHECK(validate(planes).find("members[1]: reads 7 planes, members[0] 3") != std::string::npos);
}

TEST_CASE("a vote's file reads back as the same vote; a vote of one is the version-2 file of its detector") {
  const Vote v = random_vote(3, 2);
  const json j = vote_to_json(v, {{"seed", 4}});
  CHECK(j.at("version") == kVoteFormatVersion);
  const VoteFile back = vote_from_json(json::parse(j.dump()));
  CHECK(back.vote == v);
  CHECK(back.meta == json{{"seed", 4}});

  const Vote one = Vote::of(random_detector(3));
  const json single = vote_to_json(one);
  CHECK(single.at("version") == kDetectorFormatVersion);
  CHECK(detector_from_json(single).detector == one.members.front());
  CHECK(vote_from_json(single).vote == one);
  CHECK_THROWS_AS(vote_to_json(random_vote(2, 3)), std::invalid_argument);
}

TEST_CASE("a vote file is refused by what reads one detector or one genome, naming what it is") {
  const json j = vote_to_json(random_vote(4, 2));
  CHECK(test::error_message<GenomeFormatError>([&] { detector_from_json(j); }).find("a vote of 4 detectors") !=
        std::string::npos);
  CHECK(test::error_message<GenomeFormatError>([&] { genome_from_json(j); }).find("a vote of detectors") !=
        std::string::npos);
}

TEST_CASE("a corrupt vote file is refused, naming the field and the member") {
  const json good = vote_to_json(random_vote(3, 2));
  json j = good;
  j["vote"]["members"][2]["nodes"][4]["function"] = "blur9";
  CHECK(vote_error_of(j).find("vote.members[2].nodes[4].function: unknown function 'blur9'") != std::string::npos);
  j = good;
  j["vote"]["members"][1]["version"] = 3;
  CHECK(vote_error_of(j).find("vote.members[1].version: expected 2") != std::string::npos);
  j = good;
  j["vote"]["quorum"] = 5;
  CHECK(vote_error_of(j).find("quorum 5 out of range 1..3") != std::string::npos);
  j = good;
  j["vote"]["members"] = json::array();
  CHECK(vote_error_of(j).find("vote.members: expected a non-empty array") != std::string::npos);
  j = good;
  for (int i = 0; i < 14; ++i) j["vote"]["members"].push_back(good["vote"]["members"][0]);
  CHECK(vote_error_of(j).find("17 members, at most 16") != std::string::npos);
  j = good;
  j["vote"]["weights"] = {1, 2, 3};
  CHECK(vote_error_of(j).find("vote.weights: unknown field") != std::string::npos);
  j = good;
  j.erase("vote");
  CHECK(vote_error_of(j).find("vote: missing") != std::string::npos);
}
