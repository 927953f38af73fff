#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cgpip/codegen/detector_front.hpp"
#include "cgpip/datasets/demo_scenes.hpp"
#include "cgpip/island/evaluator.hpp"
#include "cgpip/island/score_interval.hpp"
#include "cgpip/training/run_training.hpp"
#include "cgpip/training/training_report.hpp"
#include "cgpip/training/write_report.hpp"
#include "support/files.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip;
using namespace cgpip::test;
namespace fs = std::filesystem;

namespace {

Dataset small_scenes(const fs::path& dir, std::size_t validation = 2) {
  DemoSceneOptions scenes;
  scenes.train = 3;
  scenes.validation = validation;
  scenes.size = {96, 72};
  write_demo_scenes(dir, scenes);
  return load_dataset(dir);
}

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

void on_test_signal(int) {}

// A short quiet run.
TrainSettings quick_settings(int islands, std::uint64_t evaluations, std::uint64_t seed) {
  TrainSettings settings;
  settings.islands = islands;
  settings.stop.max_evaluations = evaluations;
  settings.seed = seed;
  settings.progress = false;
  return settings;
}

// The job a cluster server would hold after the same run.
JobResult as_cluster_job(const Dataset& dataset, const TrainSettings& settings, const TrainResult& run) {
  JobResult job;
  job.record.id = 4;
  job.record.name = dataset.name;
  job.record.state = JobState::done;
  job.settings.fitness = run.fitness;
  job.settings.graph_length = settings.graph_length;
  job.settings.seed = settings.seed;
  job.settings.stop = settings.stop;
  job.progress.evaluations = run.best.evaluations;
  job.progress.seconds = run.best.seconds;
  job.progress.rejected_claims = run.best.rejected_claims;
  job.progress.stop_reason = run.best.stop_reason;
  job.best =
      StoredBest{run.best.best, run.best.training.fitness, run.best.evaluations_at_best, run.best.seconds_at_best};
  job.history = run.history;
  job.dataset = dataset;
  return job;
}

// One island with the time objective, long enough for a front of several points.
TrainSettings timed_settings() {
  TrainSettings settings;
  settings.islands = 1;
  settings.stop.max_evaluations = 1500;
  settings.seed = 2;
  settings.progress = false;
  settings.search.time_objective = true;
  return settings;
}

}  // namespace

TEST_CASE("run_training stops at its stop token as an interrupted job, and leaves the signal handlers alone") {
  TempDir tmp("training_stop");
  const Dataset dataset = small_scenes(tmp.path() / "scenes");
  TrainSettings settings;
  settings.islands = 1;
  settings.stop.max_evaluations = 1'000'000'000;
  settings.stop.time_limit_seconds = 60;  // only if the token were ignored
  settings.progress = false;
  const auto previous = std::signal(SIGINT, on_test_signal);
  std::atomic<bool> stop{false}, handler_kept{false};
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    struct sigaction current {};
    ::sigaction(SIGINT, nullptr, &current);
    handler_kept = current.sa_handler == on_test_signal;
    stop = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  const TrainResult r = run_training(dataset, settings, stop);
  stopper.join();
  std::signal(SIGINT, previous);
  CHECK(handler_kept);
  CHECK(r.best.stop_reason == "interrupted");
  CHECK(r.best.has_best);
  CHECK(r.best.evaluations > 0);
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30));
}

TEST_CASE("a cluster job's report writes what the run's report writes, apart from what only a local run knows") {
  TempDir tmp("training_report");
  const Dataset dataset = small_scenes(tmp.path() / "scenes");
  const TrainSettings settings = quick_settings(2, 300, 5);
  const std::atomic<bool> never{false};
  const TrainResult run = run_training(dataset, settings, never);
  const JobResult job = as_cluster_job(dataset, settings, run);

  const fs::path local = tmp.path() / "local", cluster = tmp.path() / "cluster";
  write_report(local, training_report(dataset, settings, run), {false, false});
  const TrainingReport from_job = job_report(job, cluster / "dataset");
  CHECK_FALSE(from_job.islands);
  CHECK(from_job.dataset.root == cluster / "dataset");
  write_report(cluster, from_job, {false, false});

  for (const char* file :
       {"best.json", "history.csv", "summary.json", "overview.png", "masks/scene_03.png", "overlays/scene_04.png",
        "dataset/images/scene_00.png", "dataset/validation/masks/scene_04.png"}) {
    INFO(file);
    CHECK(fs::exists(cluster / file));
  }
  CHECK(test::read_file(local / "history.csv") == test::read_file(cluster / "history.csv"));
  CHECK(test::read_file(local / "masks" / "scene_03.png") == test::read_file(cluster / "masks" / "scene_03.png"));

  nlohmann::json a = read_json(local / "best.json"), b = read_json(cluster / "best.json");
  CHECK(b["meta"]["dataset_root"] == (cluster / "dataset").string());
  for (auto* j : {&a, &b}) (*j)["meta"].erase("dataset_root");
  CHECK(a == b);

  nlohmann::json s = read_json(local / "summary.json"), t = read_json(cluster / "summary.json");
  CHECK(s["settings"]["islands"] == 2);
  CHECK(t["settings"]["islands"] == 0);
  CHECK(s["evaluator"]["programs_run"].get<std::uint64_t>() == run.islands.stats.evaluations);
  CHECK(s["evaluator"]["programs_run"].get<std::uint64_t>() > 0);
  CHECK(s["evaluator"]["images_skipped"].get<std::uint64_t>() == run.islands.stats.images_skipped);
  CHECK(s["evaluator"]["programs_rejected_early"].get<std::uint64_t>() == run.islands.stats.rejected);
  CHECK(s["evaluator"]["programs_recalled"].get<std::uint64_t>() == run.islands.stats.recalled);
  CHECK(t["evaluator"]["programs_run"] == 0);
  CHECK(t["evaluator"]["peak_cache_bytes"] == 0);
  for (auto* j : {&s, &t}) {
    (*j)["dataset"].erase("root");
    (*j)["settings"].erase("islands");
    j->erase("evaluator");
  }
  CHECK(s == t);
}

TEST_CASE("a run with the time objective writes its front, scored and timed, and report.html plots it") {
  TempDir tmp("training_front");
  const Dataset dataset = small_scenes(tmp.path() / "scenes");
  TrainSettings settings = timed_settings();
  const std::atomic<bool> never{false};
  const TrainResult run = run_training(dataset, settings, never);
  const fs::path out = tmp.path() / "out";
  write_report(out, training_report(dataset, settings, run), {true, false});

  const std::vector<codegen::FrontEntry> front = codegen::load_front(out / "front.json");
  REQUIRE(front.size() >= 2);
  Evaluator on_training(dataset.train, FitnessType::mcc, EvaluatorOptions{.cache = false});
  double fittest = 1;
  for (const codegen::FrontEntry& e : front) {
    // Each point's stated fitness is what its detector scores on the training images.
    const Evaluation ev = on_training.evaluate(decode(e.detector.genome));
    CHECK(e.training_fitness == Approx(scores_of(ev, e.detector.inverted).fitness));
    CHECK(e.detector.inverted == (ev.confusion.mcc() < 0));
    CHECK(e.measured_ms > 0);
    fittest = std::min(fittest, e.training_fitness);
  }
  // One island evolving on every training image: the front's fittest end is as fit as the run's best.
  const auto summary = read_json(out / "summary.json");
  CHECK(fittest == Approx(summary["training"]["fitness"].get<double>()));
  CHECK(summary["front"]["points"] == front.size());
  CHECK(summary["settings"]["search"]["objectives"] == "quality,time");
  CHECK_THAT(test::read_file(out / "export" / "report.html"), Catch::Contains("Quality against time"));
  CHECK_THAT(test::read_file(out / "front.svg"), Catch::StartsWith("<svg"));

  // Without the objective there is no front.
  settings.search.time_objective = false;
  const fs::path plain = tmp.path() / "plain";
  write_report(plain, training_report(dataset, settings, run_training(dataset, settings, never)), {false, false});
  CHECK_FALSE(fs::exists(plain / "front.json"));
  CHECK(read_json(plain / "summary.json")["front"].is_null());
}

TEST_CASE("a cluster job with the time objective writes the front of its accepted bests, and report.html plots it") {
  TempDir tmp("training_job_front");
  const Dataset dataset = small_scenes(tmp.path() / "scenes");
  TrainSettings settings = timed_settings();
  const std::atomic<bool> never{false};
  const TrainResult run = run_training(dataset, settings, never);
  JobResult job = as_cluster_job(dataset, settings, run);
  job.settings.search = settings.search;
  job.front = bests_on_front(run.bests);
  REQUIRE_FALSE(job.front.empty());
  const fs::path out = tmp.path() / "out";
  write_report(out, job_report(job, out / "dataset"), {true, false});

  const std::vector<codegen::FrontEntry> front = codegen::load_front(out / "front.json");
  REQUIRE(front.size() == job.front.size());
  for (const codegen::FrontEntry& e : front)
    CHECK(std::any_of(run.bests.begin(), run.bests.end(),
                      [&](const StoredBest& b) { return b.genome == e.detector.genome; }));
  const auto summary = read_json(out / "summary.json");
  CHECK(summary["front"]["points"] == front.size());
  CHECK(summary["front"]["best_on_front"] == true);  // the job's best is its fittest accepted best
  const std::string report = test::read_file(out / "export" / "report.html");
  CHECK_THAT(report, Catch::Contains("Quality against time") && Catch::Contains("of the job's accepted bests"));
}

TEST_CASE("summary.json scores each validation image, and how far the validation MCC could move with others") {
  TempDir tmp("training_per_image");
  const Dataset dataset = small_scenes(tmp.path() / "scenes", 5);
  const TrainSettings settings = quick_settings(1, 400, 3);
  const std::atomic<bool> never{false};
  const TrainResult run = run_training(dataset, settings, never);
  const fs::path out = tmp.path() / "out";
  write_report(out, training_report(dataset, settings, run), {false, false});

  const auto summary = read_json(out / "summary.json");
  const auto& v = summary["validation_images"];
  REQUIRE(v["per_image"].size() == dataset.validation.size());
  // Each image's MCC is that of the mask written for it, and together they pool to the validation MCC.
  Confusion pooled;
  for (std::size_t i = 0; i < dataset.validation.size(); ++i) {
    const Sample& s = dataset.validation[i];
    CHECK(v["per_image"][i]["name"] == s.name);
    const cv::Mat mask = cv::imread((out / "masks" / (s.name + ".png")).string(), cv::IMREAD_GRAYSCALE);
    REQUIRE(!mask.empty());
    const Confusion c = confusion_of_masks(mask, s.target);
    CHECK(v["per_image"][i]["mcc"].get<double>() == Approx(c.mcc()).margin(1e-12));
    pooled += c;
  }
  CHECK(summary["validation"]["mcc"].get<double>() == Approx(pooled.mcc()).margin(1e-12));
  CHECK(v["mcc_low"].get<double>() <= v["mcc_high"].get<double>());
  CHECK(v["mcc_low"].get<double>() >= -1);
  CHECK(v["mcc_high"].get<double>() <= 1);
  CHECK(v["resamples"] == kDefaultResamples);

  // Without validation images there is nothing to redraw.
  const Dataset bare = small_scenes(tmp.path() / "bare", 0);
  const TrainResult bare_run = run_training(bare, settings, never);
  write_report(tmp.path() / "bare_out", training_report(bare, settings, bare_run), {false, false});
  CHECK(read_json(tmp.path() / "bare_out" / "summary.json")["validation_images"].is_null());
}
