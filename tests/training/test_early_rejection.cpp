// Early rejection (evaluator.hpp) must not change a run: one island, one seed, the same best.json byte for byte
// with it on and off, for the default search and for every lever on (other endpoints, photometric copies, images
// held out for selection). The islands' counters say how much it skipped.

#include <catch2/catch.hpp>

#include <atomic>
#include <filesystem>

#include "cgpip/genome/genome_json.hpp"
#include "cgpip/training/run_training.hpp"
#include "support/demo_samples.hpp"
#include "support/files.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip;

namespace {

std::string best_json(const Dataset& d, TrainSettings s, bool rejection, EvaluatorStats* stats) {
  s.early_rejection = rejection;
  const std::atomic<bool> stop{false};
  const TrainResult r = run_training(d, s, stop);
  *stats = r.islands.stats;
  const test::TempDir dir("early_rejection");
  const std::filesystem::path file = dir.path() / "best.json";
  save_detector(file, Detector{r.best.best, r.fitness, r.best.inverted},
                {{"evaluations_at_best", r.best.evaluations_at_best},
                 {"training_fitness", r.best.training.fitness},
                 {"validation_fitness", r.best.validation.fitness}});
  return test::read_file(file);
}

}  // namespace

TEST_CASE("a run writes the same best.json byte for byte with early rejection on and off") {
  Dataset d;
  d.name = "demo";
  d.train = test::demo_samples(0, 6, {160, 120});
  d.validation = test::demo_samples(6, 3, {160, 120});
  for (const char* preset : {"default", "all"}) {
    INFO("preset " << preset);
    TrainSettings s;
    s.islands = 1;
    s.stop.max_evaluations = 3000;
    s.seed = 5;
    s.progress = false;
    s.search = *search_preset(preset);
    EvaluatorStats on, off;
    const std::string with = best_json(d, s, true, &on), without = best_json(d, s, false, &off);
    REQUIRE_FALSE(with.empty());
    CHECK(with == without);
    CHECK(on.rejected > 0);
    CHECK(on.images_skipped >= on.rejected);
    CHECK(off.rejected == 0);
    CHECK(on.operations_computed < off.operations_computed);
  }
}
