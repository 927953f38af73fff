// What an export refuses before it writes anything: a dataset that cannot score the detector or vote it is given.
// Each message names the file and the cause, and the export folder is left without a manifest, so no half-written
// export passes for a whole one.

#include <catch2/catch.hpp>

#include <filesystem>

#include "cgpip/codegen/export_detector.hpp"
#include "cgpip/codegen/export_manifest.hpp"
#include "cgpip/genome/rng.hpp"
#include "support/demo_samples.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip;
using namespace cgpip::codegen;

namespace {

Detector detector_reading(int planes, FitnessType type = FitnessType::mcc) {
  Rng rng(3);
  return Detector{random_genome(20, planes, rng), type, false};
}

}  // namespace

TEST_CASE("an export refuses a dataset that cannot score its detector or vote, naming the cause") {
  test::TempDir dir("export_refusals");
  Dataset masks = test::demo_dataset();
  Dataset targets = masks;
  targets.kind = TargetKind::image;
  Dataset empty = masks;
  empty.train.clear();
  const auto refused = [&](const auto& request, const Dataset& data, auto exporter) {
    auto r = request;
    r.source = "run/best.json";
    r.dataset = &data;
    std::string message;
    try {
      exporter(r, dir.path() / "out");
    } catch (const std::invalid_argument& e) {
      message = e.what();
    }
    CHECK_FALSE(std::filesystem::exists(dir.path() / "out" / kExportManifestName));
    return message;
  };
  const auto detector = [](const ExportRequest& r, const std::filesystem::path& out) { export_detector(r, out); };
  const auto vote = [](const VoteExportRequest& r, const std::filesystem::path& out) { export_vote(r, out); };

  ExportRequest one;
  one.detector = detector_reading(3);
  CHECK(refused(one, masks, detector) == "run/best.json: the genome reads 3 planes, the dataset's images give 7");
  one.detector = detector_reading(7, FitnessType::mae);
  CHECK(refused(one, masks, detector) == "run/best.json: a mae genome needs a dataset with targets/");
  one.detector = detector_reading(7);
  CHECK(refused(one, targets, detector) == "run/best.json: a mcc genome needs a dataset with masks/");
  CHECK(refused(one, empty, detector) == "the dataset has no training images");

  VoteExportRequest two;
  two.vote.members = {detector_reading(3), detector_reading(3)};
  two.vote.quorum = 1;
  CHECK(refused(two, masks, vote) == "run/best.json: the members read 3 planes, the dataset's images give 7");
  two.vote.members = {detector_reading(7), detector_reading(7)};
  CHECK(refused(two, targets, vote) == "run/best.json: a vote of detectors needs a dataset with masks/");
  CHECK(refused(two, empty, vote) == "the dataset has no training images");
}
