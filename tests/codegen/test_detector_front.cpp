#include <catch2/catch.hpp>

#include <algorithm>

#include "cgpip/codegen/detector_front.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/program_cost.hpp"
#include "cgpip/genome/rng.hpp"
#include "codegen/test_frames.hpp"

using namespace cgpip;
using namespace cgpip::codegen;
using cgpip::test::demo_training;

namespace {

std::vector<FrontEntry> random_entries(std::size_t n, Rng& rng) {
  std::vector<FrontEntry> out;
  for (std::size_t i = 0; i < n; ++i) {
    FrontEntry e;
    e.detector = {random_genome(20, 7, rng), FitnessType::mcc, rng.chance(0.5)};
    e.training_fitness = rng.uniform01();
    e.training_mcc = 1 - e.training_fitness;
    if (rng.chance(0.7)) e.validation_mcc = rng.uniform_real(-1, 1);
    e.estimated_ms = rng.uniform_real(0, 5);
    e.measured_ms = rng.uniform_real(0, 5);
    e.operations = rng.uniform_int(0, 20);
    e.size = {320, 240};
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace

TEST_CASE("a front survives its JSON file") {
  Rng rng(2);
  const std::vector<FrontEntry> entries = random_entries(12, rng);
  const std::vector<FrontEntry> back = front_from_json(nlohmann::json::parse(front_to_json(entries).dump()));
  REQUIRE(back.size() == entries.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    CHECK(back[i].detector == entries[i].detector);
    CHECK(back[i].training_fitness == entries[i].training_fitness);
    CHECK(back[i].validation_mcc == entries[i].validation_mcc);
    CHECK(back[i].measured_ms == entries[i].measured_ms);
    CHECK(back[i].operations == entries[i].operations);
    CHECK(back[i].size == entries[i].size);
  }
}

TEST_CASE("a bad front file is refused with the field that is wrong") {
  Rng rng(3);
  const nlohmann::json good = front_to_json(random_entries(2, rng));
  auto refused = [](const nlohmann::json& j, const std::string& says) {
    try {
      front_from_json(j);
      FAIL("accepted");
    } catch (const GenomeFormatError& e) {
      CHECK_THAT(e.what(), Catch::Contains(says));
    }
  };
  refused(nlohmann::json::array(), "not a front file");
  nlohmann::json j = good;
  j["version"] = 9;
  refused(j, "version");
  j = good;
  j["entries"][1]["measured_ms"] = -1;
  refused(j, "entries[1].measured_ms");
  j = good;
  j["entries"][0]["validation_mcc"] = 3;
  refused(j, "entries[0].validation_mcc");
  j = good;
  j["entries"][0]["detector"]["nodes"][0]["function"] = "blur9";
  refused(j, "entries[0].detector");
  j = good;
  j["entries"][1]["size"] = {0, 10};
  refused(j, "entries[1].size");
  j = good;
  for (std::size_t i = 0; i < kMaxFrontEntries; ++i) j["entries"].push_back(good["entries"][0]);
  refused(j, "at most 256");
}

TEST_CASE("a time budget picks the fittest detector measured within it") {
  Rng rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<FrontEntry> entries = random_entries(10, rng);
    const double budget = rng.uniform_real(0, 5);
    const std::optional<std::size_t> pick = pick_by_time(entries, budget);
    std::vector<const FrontEntry*> within;
    for (const FrontEntry& e : entries)
      if (e.measured_ms <= budget) within.push_back(&e);
    if (within.empty()) {
      CHECK_FALSE(pick);
      continue;
    }
    REQUIRE(pick);
    CHECK(entries[*pick].measured_ms <= budget);
    for (const FrontEntry* e : within) CHECK(entries[*pick].training_fitness <= e->training_fitness);
  }
}

TEST_CASE("the plot marks every point, the validation beside it, and rings the chosen one") {
  Rng rng(6);
  const std::vector<FrontEntry> entries = random_entries(7, rng);
  const std::string svg = front_svg(entries, 2);
  const auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = svg.find(what); at != std::string::npos; at = svg.find(what, at + 1)) ++n;
    return n;
  };
  const auto with_validation =
      std::count_if(entries.begin(), entries.end(), [](const FrontEntry& e) { return e.validation_mcc.has_value(); });
  CHECK(count("fill=\"#1f77b4\"") == entries.size());
  CHECK(count("stroke=\"#d62728\"") == static_cast<std::size_t>(with_validation));
  CHECK(count("stroke-width=\"2\"") == 1);
  CHECK(svg.find("<svg") == 0);
}

TEST_CASE("the entries of a front are scored on the training images and timed") {
  const std::vector<Sample> train = demo_training(3, {96, 72});
  Dataset d;
  d.name = "scenes";
  d.kind = TargetKind::mask;
  d.train = train;
  Rng rng(8);
  ParetoFront front(64);
  Evaluator ev(d.train, FitnessType::mcc);
  for (int i = 0; i < 30; ++i) {
    const Individual ind = make_individual(random_genome(20, 7, rng), ev);
    front.offer(ind, estimated_program_ms(ind.program));
  }
  const std::vector<FrontEntry> entries = front_entries(front, d, FitnessType::mcc, 0.2);
  REQUIRE(entries.size() == front.points().size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    CHECK(entries[i].measured_ms > 0);
    CHECK(entries[i].size == cv::Size(96, 72));
    if (i) CHECK(entries[i - 1].measured_ms <= entries[i].measured_ms);
    CHECK(entries[i].training_fitness == Approx(1 - std::abs(*entries[i].training_mcc)));
    CHECK_FALSE(entries[i].validation_mcc);
  }
}
