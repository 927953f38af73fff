#include "training_run.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cgpip/codegen/export_detector.hpp"
#include "cgpip/codegen/training_images.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/codegen/overlay.hpp"
#include "cgpip/functions/ops.hpp"
#include "cgpip/island/island_pool.hpp"
#include "cgpip/server/cluster.hpp"
#include "detections.hpp"

#include <opencv2/imgcodecs.hpp>

namespace cgpip {

namespace {

std::atomic<bool> g_interrupted{false};
void on_interrupt(int) { g_interrupted = true; }

std::string clock_text(double seconds) {
  const auto s = static_cast<long>(seconds);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

std::string progress_line(const JobSnapshot& s, FitnessType type, double rate) {
  std::ostringstream o;
  o << "evals " << s.evaluations << "  " << std::fixed << std::setprecision(0) << rate << "/s  best "
    << std::setprecision(4) << s.training.fitness;
  if (type == FitnessType::mcc)
    o << "  train MCC " << std::setprecision(3) << s.training.mcc() << "  val MCC " << s.validation.mcc();
  else
    o << "  val MAE " << std::setprecision(3) << s.validation.mean_abs_error;
  o << "  " << clock_text(s.seconds);
  return o.str();
}

}  // namespace

TrainResult run_training(const Dataset& dataset, const TrainSettings& settings) {
  TrainResult result;
  result.fitness = settings.fitness.value_or(dataset.kind == TargetKind::mask ? FitnessType::mcc : FitnessType::mae);
  // The same server and island code as `cgpip server` and `cgpip island`, joined by function calls
  // instead of DDS, and with the store in memory.
  JobStore store(":memory:");
  Cluster cluster(store);
  JobSettings job;
  job.fitness = result.fitness;
  job.graph_length = settings.graph_length;
  job.seed = settings.seed;
  job.stop = settings.stop;
  const std::int64_t id = cluster.submit(dataset.name, job, dataset);

  IslandPoolSettings pool;
  pool.islands = settings.islands;
  pool.evaluator.cache = settings.cache_mb > 0;
  pool.evaluator.cache_bytes = (settings.cache_mb << 20) / static_cast<std::size_t>(std::max(1, settings.islands));
  std::atomic<bool> stop_islands{false};
  std::exception_ptr failure;
  IslandPoolReport islands;
  std::thread runner([&] {
    try {
      islands = run_island_pool(cluster, pool, stop_islands);
    } catch (...) {
      failure = std::current_exception();
    }
  });

  g_interrupted = false;
  auto previous = std::signal(SIGINT, on_interrupt);
  const bool tty = isatty(STDERR_FILENO);
  auto last_print = std::chrono::steady_clock::now();
  std::uint64_t last_evals = 0;
  double last_seconds = 0;
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (g_interrupted) {
      g_interrupted = false;
      try {
        cluster.cancel(id, "interrupted");
      } catch (const ClusterError&) {
      }  // it ended meanwhile
    }
    cluster.tick();
    if (!cluster.is_running(id) || failure) break;
    const std::optional<JobSnapshot> s = cluster.snapshot(id);
    const auto now = std::chrono::steady_clock::now();
    if (!s || !settings.progress || now - last_print < std::chrono::milliseconds(tty ? 500 : 5000)) continue;
    const double dt = s->seconds - last_seconds;
    const double rate = dt > 0 ? static_cast<double>(s->evaluations - last_evals) / dt : 0;
    last_evals = s->evaluations, last_seconds = s->seconds, last_print = now;
    std::cerr << (tty ? "\r\033[K" : "") << progress_line(*s, result.fitness, rate) << (tty ? "" : "\n") << std::flush;
  }
  stop_islands = true;
  runner.join();
  std::signal(SIGINT, previous);
  if (failure) std::rethrow_exception(failure);
  result.best = *cluster.snapshot(id);
  result.history = store.sync_history(id);
  result.islands.islands = islands.runs;
  result.islands.stats = islands.stats;
  result.islands.peak_cache_bytes = islands.peak_cache_bytes;
  if (settings.progress) {
    const double rate = result.best.seconds > 0 ? static_cast<double>(result.best.evaluations) / result.best.seconds : 0;
    std::cerr << (tty ? "\r\033[K" : "") << progress_line(result.best, result.fitness, rate) << "  ("
              << result.best.stop_reason << ")\n";
  }
  return result;
}

namespace {

nlohmann::json scores_json(const Scores& s, FitnessType type) {
  if (type == FitnessType::mae) return {{"mean_abs_error", s.mean_abs_error}};
  return {{"fitness", s.fitness},       {"mcc", s.mcc()},
          {"accuracy", s.confusion.accuracy()}, {"precision", s.confusion.precision()},
          {"recall", s.confusion.recall()},     {"tp", s.confusion.tp}, {"fp", s.confusion.fp},
          {"tn", s.confusion.tn},               {"fn", s.confusion.fn}};
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace

void write_training_outputs(const std::filesystem::path& dir, const Dataset& dataset, const TrainSettings& settings,
                            const TrainResult& r) {
  std::filesystem::create_directories(dir);
  const JobSnapshot& b = r.best;
  if (!b.has_best) throw std::runtime_error("the run ended before any individual was evaluated");
  // Only what the seed and settings determine goes into best.json, so one island and one seed give the
  // same file byte for byte; times go to summary.json.
  const Detector detector{b.best, r.fitness, b.inverted};
  nlohmann::json meta = {{"training_fitness", b.training.fitness},
                         {"dataset", dataset.name},
                         {"seed", settings.seed}};
  meta.update(codegen::training_images_meta(dataset));
  save_detector(dir / "best.json", detector, meta);

  std::ostringstream csv;
  csv << "seconds,evaluations,island,claimed_fitness,best_fitness,validation_" << to_string(r.fitness) << ",improved\n";
  csv << std::setprecision(10);
  for (const SyncRecord& h : r.history)
    csv << h.seconds << ',' << h.evaluations << ',' << h.island << ',' << h.claimed_fitness << ',' << h.best_fitness
        << ',' << h.validation << ',' << (h.improved ? 1 : 0) << '\n';
  write_text(dir / "history.csv", csv.str());

  const Phenotype program = decode(b.best);
  const auto& shown = dataset.validation.empty() ? dataset.train : dataset.validation;
  std::vector<std::pair<std::string, cv::Mat>> sheet;
  for (const Sample& s : shown) {
    if (r.fitness == FitnessType::mcc) {
      const cv::Mat mask = detect(detector, program, s.planes);
      write_detection(dir, s.name, s.frame, mask);
      sheet.emplace_back(s.name, codegen::detection_overlay(s.frame, mask));
    } else {
      const cv::Mat out = run_program(program, s.planes);
      write_filtered(dir, s.name, out);
      sheet.emplace_back(s.name, ops::saturate8(out));
    }
  }
  // All detections in one picture, to be looked at first.
  if (!sheet.empty() && !cv::imwrite((dir / "overview.png").string(), contact_sheet(sheet)))
    throw std::runtime_error("cannot write " + (dir / "overview.png").string());

  // Every trained detector leaves with its code, graph and report. A failure here must not lose the run's
  // results, which are written already, so it is reported and the run goes on.
  nlohmann::json exported = nullptr;
  if (settings.export_code) {
    try {
      codegen::ExportRequest request;
      request.detector = detector;
      request.meta = meta;
      request.source = (dir / "best.json").string();
      request.dataset = &dataset;
      const codegen::ExportSummary e = codegen::export_detector(request, dir / "export");
      if (settings.progress) std::cerr << "cgpip: " << codegen::describe(e, dir / "export");
      exported = {{"folder", (dir / "export").string()}, {"class", e.class_name}, {"active_nodes", e.active_nodes},
                  {"operations", e.operations}, {"inverted", e.detector.inverted}, {"notes", e.notes}};
      if (e.pruning)
        exported["pruning"] = {{"active_nodes_before", e.pruning->active_before},
                               {"operations_before", e.pruning->operations_before},
                               {"fitness_before", e.pruning->fitness_before},
                               {"fitness_after", e.pruning->fitness_after}};
    } catch (const std::exception& e) {
      std::cerr << "cgpip: warning: the export of the detector failed: " << e.what() << "\n";
      exported = {{"error", e.what()}};
    }
  }

  const ArchipelagoReport& isl = r.islands;
  nlohmann::json summary = {
      {"dataset", {{"name", dataset.name}, {"root", dataset.root.string()}, {"training_images", dataset.train.size()},
                   {"validation_images", dataset.validation.size()}, {"planes", dataset.plane_count()}}},
      {"fitness_type", std::string(to_string(r.fitness))},
      {"training", scores_json(b.training, r.fitness)},
      {"validation", dataset.validation.empty() ? nlohmann::json(nullptr) : scores_json(b.validation, r.fitness)},
      {"inverted", b.inverted},
      {"evaluations", b.evaluations},
      {"evaluations_at_best", b.evaluations_at_best},
      {"seconds", b.seconds},
      {"seconds_at_best", b.seconds_at_best},
      {"evaluations_per_second", b.seconds > 0 ? static_cast<double>(b.evaluations) / b.seconds : 0.0},
      {"stop_reason", b.stop_reason},
      {"syncs", b.syncs},
      {"rejected_claims", b.rejected_claims},
      {"active_nodes", program.active_nodes.size()},
      {"operations", program.ops.size()},
      {"settings", {{"islands", settings.islands}, {"graph_length", settings.graph_length}, {"seed", settings.seed},
                    {"max_evaluations", settings.stop.max_evaluations}, {"target_fitness", settings.stop.target_fitness},
                    {"time_limit_seconds", settings.stop.time_limit_seconds}, {"cache_mb", settings.cache_mb}}},
      {"evaluator", {{"programs_run", isl.stats.evaluations}, {"operations_computed", isl.stats.operations_computed},
                     {"operations_reused", isl.stats.operations_reused},
                     {"peak_cache_bytes", isl.peak_cache_bytes}}},
      {"warnings", dataset.warnings},
      {"export", exported}};
  write_text(dir / "summary.json", summary.dump(2) + "\n");
}

namespace {

// The job's images as a dataset folder inside the results, since they may exist nowhere else on this
// machine; best.json then names them, and `cgpip export DIR/best.json` prunes against them later.
Dataset save_job_images(const std::filesystem::path& root, Dataset dataset) {
  const std::string targets = dataset.kind == TargetKind::mask ? "masks" : "targets";
  for (auto* part : {&dataset.train, &dataset.validation}) {
    const std::filesystem::path base = part == &dataset.train ? root : root / "validation";
    std::filesystem::create_directories(base / "images");
    std::filesystem::create_directories(base / targets);
    for (Sample& s : *part) {
      s.image_path = base / "images" / (s.name + ".png");
      cv::Mat target = s.target;
      if (dataset.kind == TargetKind::image) s.target.convertTo(target, CV_8U);
      if (!cv::imwrite(s.image_path.string(), s.frame) ||
          !cv::imwrite((base / targets / (s.name + ".png")).string(), target))
        throw std::runtime_error("cannot write the job's image " + s.name + " into " + base.string());
    }
  }
  dataset.root = root;
  return dataset;
}

}  // namespace

void write_job_results(const std::filesystem::path& dir, const JobResult& job, bool export_code, bool progress) {
  if (!job.best) throw std::runtime_error("job " + std::to_string(job.record.id) + " has no best individual yet");
  const Dataset dataset = save_job_images(dir / "dataset", job.dataset);
  TrainSettings settings;
  settings.islands = 0;  // a cluster's islands come and go
  settings.stop = job.settings.stop;
  settings.fitness = job.settings.fitness;
  settings.graph_length = job.settings.graph_length;
  settings.seed = job.settings.seed;
  settings.export_code = export_code;
  settings.progress = progress;
  JobCoordinator scorer(dataset.train, dataset.validation, job.settings.fitness, job.settings.stop);
  scorer.resume(job.best->genome, job.progress.evaluations, job.progress.seconds, job.progress.rejected_claims);
  TrainResult result;
  result.fitness = job.settings.fitness;
  result.best = scorer.snapshot();
  result.best.seconds = job.progress.seconds;
  result.best.evaluations_at_best = job.best->evaluations;
  result.best.seconds_at_best = job.best->seconds;
  result.best.syncs = job.history.size();
  result.best.stop_reason = job.progress.stop_reason.empty() ? job.record.state : job.progress.stop_reason;
  result.history = job.history;
  write_training_outputs(dir, dataset, settings, result);
}

}  // namespace cgpip
