// The thesis' search is still the thesis' algorithm, draw for draw: a run with SearchSettings::thesis() writes the
// very file that the build before the search's levers wrote for the same run (tests/data/README.md).

#include <catch2/catch.hpp>

#include <atomic>
#include <filesystem>

#include "cgpip/genome/genome_json.hpp"
#include "cgpip/training/run_training.hpp"
#include "support/demo_samples.hpp"
#include "support/files.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip;

TEST_CASE("the thesis preset reproduces a run of the build before the levers, byte for byte") {
  Dataset d;
  d.name = "demo";
  d.train = test::demo_samples(0, 5, {160, 120});
  d.validation = test::demo_samples(5, 3, {160, 120});
  TrainSettings s;
  s.islands = 1;
  s.stop.max_evaluations = 3000;
  s.seed = 3;
  s.progress = false;
  s.search = *search_preset("thesis");
  const std::atomic<bool> stop{false};
  const TrainResult r = run_training(d, s, stop);
  const test::TempDir dir("thesis_preset");
  const std::filesystem::path written = dir.path() / "best.json";
  save_detector(written, Detector{r.best.best, FitnessType::mcc, r.best.inverted},
                {{"evaluations_at_best", r.best.evaluations_at_best}, {"training_fitness", r.best.training.fitness}});
  const std::string reference =
      test::read_file(std::filesystem::path(CGPIP_SOURCE_DIR) / "tests/data/thesis_reference/demo_seed3.json");
  REQUIRE_FALSE(reference.empty());
  CHECK(test::read_file(written) == reference);

  // Every lever on is another search: the same run ends elsewhere.
  s.search = *search_preset("all");
  const TrainResult other = run_training(d, s, stop);
  CHECK_FALSE(other.best.best == r.best.best);
}
