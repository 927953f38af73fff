// The result tables of RESULTS.md are only as good as the benchmarks that print them: these run the real
// bench_segmentation and bench_noise on tiny budgets and check their figures against independent
// recomputation (the baselines refitted here, the saved genomes scored again with the evaluator).

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cgpip/baselines/otsu_plane.hpp"
#include "cgpip/baselines/pixel_forest.hpp"
#include "cgpip/baselines/plane_threshold.hpp"
#include "cgpip/datasets/dataset.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/phenotype.hpp"
#include "cgpip/island/evaluator.hpp"
#include "support/files.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip;
namespace fs = std::filesystem;

namespace {

int run(const std::string& command, const fs::path& log) {
  return std::system((command + " > '" + log.string() + "' 2>&1").c_str());
}

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

// bench_segmentation on magnetic_tile crack at a tiny budget, writing t.json and g/ into dir; extra options added.
int run_crack(const fs::path& data, const fs::path& dir, const std::string& extra) {
  const std::string command = std::string(CGPIP_BINARY_DIR) + "/bench/bench_segmentation --datasets '" + data.string() +
                              "' --only \"magnetic_tile crack\" " + extra + " --runs 2 --max-evals 150 --islands 1 " +
                              "--size 96x72 --json '" + (dir / "t.json").string() + "' --save-genomes '" +
                              (dir / "g").string() + "'";
  return run(command, dir / "log");
}

// The task as bench_segmentation loads it.
Dataset crack_task(const fs::path& data) {
  LoadOptions load;
  load.resize = cv::Size(96, 72);
  load.name_prefix = "crack_";
  load.train_count = 10;
  load.validation_count = 10;
  return load_dataset(data / "magnetic_tile", load);
}

double mean_of(const nlohmann::json& runs, const char* field) {
  double sum = 0;
  for (const auto& r : runs) sum += r[field].get<double>();
  return sum / static_cast<double>(runs.size());
}

}  // namespace

TEST_CASE("bench_segmentation reports what its baselines and its saved detectors score on the validation images") {
  const fs::path data = fs::path(CGPIP_SHARED_DIR) / "datasets";
  if (!fs::exists(data / "magnetic_tile")) {  // a lone clone: the public datasets are not beside it
    WARN("skipped: " << (data / "magnetic_tile").string() << " is absent");
    return;
  }
  test::TempDir dir("bench_seg");
  REQUIRE(run_crack(data, dir.path(), "") == 0);
  const nlohmann::json j = read_json(dir.path() / "t.json");
  REQUIRE(j["tasks"].size() == 1);
  const nlohmann::json& t = j["tasks"][0];

  const Dataset d = crack_task(data);
  CHECK(t["train_images"] == d.train.size());
  CHECK(t["validation_images"] == d.validation.size());

  const auto& base = t["baselines"];
  REQUIRE(base.size() == 3);
  CHECK(base[0]["validation_mcc"].get<double>() ==
        Approx(score_plane_threshold(fit_plane_threshold(d.train), d.validation).mcc()));
  CHECK(base[1]["validation_mcc"].get<double>() ==
        Approx(score_otsu_plane(fit_otsu_plane(d.train), d.validation).mcc()));
  // Another process, the same seed: the forest is the same one.
  CHECK(base[2]["validation_mcc"].get<double>() == Approx(PixelForest::fit(d.train).score(d.validation).mcc()));

  const auto& runs = t["cgpip"]["runs"];
  REQUIRE(runs.size() == 2);
  for (const auto& r : runs) {
    const fs::path file =
        dir.path() / "g" / ("magnetic_tile_crack_seed" + std::to_string(r["seed"].get<int>()) + ".json");
    const Detector saved = load_detector(file).detector;
    CHECK(saved.fitness_type == FitnessType::mcc);
    const Genome& g = saved.genome;
    const bool inverted = saved.inverted;
    Evaluator val(d.validation, FitnessType::mcc, EvaluatorOptions{.cache = false});
    const double mcc = held_out_scores_of(val.evaluate(decode(g)), FitnessType::mcc, inverted).mcc();
    CHECK(r["validation_mcc"].get<double>() == Approx(mcc).margin(1e-9));
    CHECK(r["evaluations_at_best"].get<std::uint64_t>() <= r["evaluations"].get<std::uint64_t>());
    CHECK(r["pruned_operations"].get<int>() <= r["operations"].get<int>());
    CHECK(r["pruned_ms_per_frame"].get<double>() > 0);
  }
  CHECK(t["cgpip"]["validation_mcc"]["mean"].get<double>() == Approx(mean_of(runs, "validation_mcc")));

  // The paired bootstrap's difference, on the images as drawn, is the table's: the runs' mean minus the best
  // baseline's MCC; its interval is over the validation images.
  const auto& paired = t["against_best_baseline"];
  double best = -1;
  std::string best_name;
  for (const auto& b : base)
    if (b["validation_mcc"].get<double>() > best) best = b["validation_mcc"], best_name = b["name"];
  CHECK(paired["baseline"] == best_name);
  CHECK(paired["difference"].get<double>() == Approx(mean_of(runs, "validation_mcc") - best).margin(1e-9));
  CHECK(paired["images"] == d.validation.size());
  CHECK(paired["low"].get<double>() <= paired["high"].get<double>());
}

TEST_CASE("bench_segmentation --inner scores on the training images only, in two folds that alternate by run") {
  const fs::path data = fs::path(CGPIP_SHARED_DIR) / "datasets";
  if (!fs::exists(data / "magnetic_tile")) {
    WARN("skipped: " << (data / "magnetic_tile").string() << " is absent");
    return;
  }
  test::TempDir dir("bench_inner");
  REQUIRE(run_crack(data, dir.path(), "--inner") == 0);
  const nlohmann::json t = read_json(dir.path() / "t.json")["tasks"][0];

  const Dataset d = crack_task(data);
  const auto half = static_cast<std::ptrdiff_t>((d.train.size() + 1) / 2);
  const std::vector<Sample> first(d.train.begin(), d.train.begin() + half),
      second(d.train.begin() + half, d.train.end());
  // Fold 1 trains on the first half and scores on the second; fold 2 the other way round.
  const std::vector<std::pair<const std::vector<Sample>*, const std::vector<Sample>*>> folds = {{&first, &second},
                                                                                                {&second, &first}};
  Confusion pooled;
  for (const auto& [train, held] : folds) pooled += score_plane_threshold(fit_plane_threshold(*train), *held);
  CHECK(t["baselines"][0]["validation_mcc"].get<double>() == Approx(pooled.mcc()));

  CHECK(t["against_best_baseline"].is_null());  // the runs score different folds: nothing to pair

  const auto& runs = t["cgpip"]["runs"];
  REQUIRE(runs.size() == 2);
  for (const auto& r : runs) {
    const int seed = r["seed"].get<int>();
    const Detector saved =
        load_detector(dir.path() / "g" / ("magnetic_tile_crack_seed" + std::to_string(seed) + ".json")).detector;
    const std::vector<Sample>& held = *folds[static_cast<std::size_t>(seed - 1) % 2].second;
    Evaluator ev(held, FitnessType::mcc, EvaluatorOptions{.cache = false});
    CHECK(r["validation_mcc"].get<double>() ==
          Approx(held_out_scores_of(ev.evaluate(decode(saved.genome)), FitnessType::mcc, saved.inverted).mcc())
              .margin(1e-9));
  }

  // bench_vote_of_runs re-scores the saved detectors on the same folds. With one run per fold, each fold's vote is
  // that run's mask, so the runs alone and both votes all give the bench's mean.
  const fs::path table = dir.path() / "vote.md";
  REQUIRE(run(std::string(CGPIP_BINARY_DIR) + "/bench/bench_vote_of_runs --datasets '" + data.string() +
                  "' --genomes '" + (dir.path() / "g").string() +
                  "' --search '' --runs 2 --size 96x72 --only \"magnetic_tile crack\"",
              table) == 0);
  const std::string text = test::read_file(table);
  char row[160];
  const double mean = mean_of(runs, "validation_mcc");
  std::snprintf(row, sizeof row, "| magnetic_tile crack | %.3f (", mean);
  CHECK_THAT(text, Catch::Contains(row));
  std::snprintf(row, sizeof row, ") | %.3f | %.3f |", mean, mean);
  CHECK_THAT(text, Catch::Contains(row));
}

TEST_CASE(
    "bench_noise gives the same tables one run at a time as two at once, with baselines in their expected order") {
  const fs::path data = fs::path(CGPIP_SHARED_DIR) / "datasets" / "noise";
  if (!fs::exists(data)) {
    WARN("skipped: " << data.string() << " is absent");
    return;
  }
  test::TempDir dir("bench_noise");
  // Both protocols one run at a time, both two at once, and the thesis protocol alone.
  const std::vector<std::string> extra = {"--parallel 1", "--parallel 2", "--parallel 2 --protocol thesis"};
  std::vector<nlohmann::json> j;
  for (std::size_t k = 0; k < extra.size(); ++k) {
    const fs::path out = dir.path() / ("n" + std::to_string(k) + ".json");
    const std::string command = std::string(CGPIP_BINARY_DIR) + "/bench/bench_noise --dataset '" + data.string() +
                                "' --size 32x32 --runs 2 --max-evals 300 --gaussian-max-evals 300 --islands 1 " +
                                extra[k] + " --json '" + out.string() + "' --save-genomes '" +
                                (dir.path() / "g").string() + "'";
    REQUIRE(run(command, dir.path() / "log") == 0);
    j.push_back(read_json(out)["protocols"]);
  }
  REQUIRE(j[0].size() == 2);
  REQUIRE(j[2].size() == 1);
  for (const char* protocol : {"thesis", "covering"}) {
    INFO(protocol);
    CHECK(j[0][protocol]["settings"]["protocol"] == protocol);
    for (const char* kind : {"salt_and_pepper", "gaussian"}) {
      INFO(kind);
      const auto& a = j[0][protocol][kind]["cgpip"];
      CHECK(a["test_mae"] == j[1][protocol][kind]["cgpip"]["test_mae"]);  // one island, one seed: one run, anywhere
      const std::vector<double> e = a["test_mae"].get<std::vector<double>>();
      REQUIRE(e.size() == 2);
      CHECK(a["mean"].get<double>() == Approx((e[0] + e[1]) / 2));
      CHECK(a["best"].get<double>() == Approx(std::min(e[0], e[1])));
      const auto& base = j[0][protocol][kind]["baselines"];
      REQUIRE(base.size() == 4);
      CHECK(base[0]["name"] == "noisy input (do nothing)");
      // The test images are the same in both protocols, so doing nothing scores the same.
      CHECK(base[0]["test_mae"] == j[0]["thesis"][kind]["baselines"][0]["test_mae"]);
      for (int seed = 1; seed <= 2; ++seed) {
        const std::string name = std::string(std::string(kind) == "gaussian" ? "noise_gaussian" : "noise_salt_pepper") +
                                 "_seed" + std::to_string(seed) + ".json";
        CHECK(fs::is_regular_file(dir.path() / "g" / protocol / name));
      }
    }
    // Salt and pepper: the plain 3x3 median helps, and the switching median, which leaves the clean pixels
    // alone, helps more. (A 5x5 median blurs the textured test images more than the noise hurts them.)
    const auto& sp = j[0][protocol]["salt_and_pepper"]["baselines"];
    CHECK(sp[1]["name"] == "median 3x3");
    CHECK(sp[3]["name"] == "switching median 3x3");
    CHECK(sp[1]["test_mae"].get<double>() < sp[0]["test_mae"].get<double>());
    CHECK(sp[3]["test_mae"].get<double>() < sp[1]["test_mae"].get<double>());
    // Gaussian: every filter chosen on the training images is better than doing nothing.
    const auto& ga = j[0][protocol]["gaussian"]["baselines"];
    for (std::size_t b = 1; b < ga.size(); ++b)
      CHECK(ga[b]["test_mae"].get<double>() < ga[0]["test_mae"].get<double>());
  }
  // The covering protocol's runs beside them do not change the thesis protocol's figures.
  for (const char* kind : {"salt_and_pepper", "gaussian"}) {
    INFO(kind);
    for (const char* field : {"test_mae", "test_mae_per_image", "train_mae", "evaluations"})
      CHECK(j[2]["thesis"][kind]["cgpip"][field] == j[0]["thesis"][kind]["cgpip"][field]);
    CHECK(j[2]["thesis"][kind]["baselines"] == j[0]["thesis"][kind]["baselines"]);
  }
}
