#include "cgpip/training/write_report.hpp"

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cgpip/codegen/detector_front.hpp"
#include "cgpip/codegen/export_detector.hpp"
#include "cgpip/codegen/overlay.hpp"
#include "cgpip/codegen/training_images.hpp"
#include "cgpip/functions/ops.hpp"
#include "cgpip/genome/detector.hpp"
#include "cgpip/genome/genome_json.hpp"
#include "cgpip/genome/interpreter.hpp"
#include "cgpip/island/score_interval.hpp"
#include "cgpip/island/vote_scores.hpp"
#include "cgpip/training/detections.hpp"

namespace cgpip {

namespace {

nlohmann::json scores_json(const Scores& s, FitnessType type) {
  if (type == FitnessType::mae) return {{"mean_abs_error", s.mean_abs_error}};
  return {{"fitness", s.fitness},
          {"mcc", s.mcc()},
          {"accuracy", s.confusion.accuracy()},
          {"precision", s.confusion.precision()},
          {"recall", s.confusion.recall()},
          {"tp", s.confusion.tp},
          {"fp", s.confusion.fp},
          {"tn", s.confusion.tn},
          {"fn", s.confusion.fn}};
}

// The members' runs of a vote, in order; empty for one detector.
std::vector<const JobSnapshot*> member_runs(const TrainingReport& r) {
  std::vector<const JobSnapshot*> members;
  for (const TrainingReport::VoteMember& m : r.vote) members.push_back(&m.best);
  return members;
}

nlohmann::json endpoint_json(const EndpointGenes& e) {
  return {{"kind", std::string(to_string(e.kind))}, {"block_radius", e.block_radius}, {"offset", e.offset}};
}

// Each member of a vote: its seed, how its search went, and its scores alone beside the vote's.
nlohmann::json vote_json(const TrainingReport& r, const std::vector<Phenotype>& programs) {
  nlohmann::json members = nlohmann::json::array();
  for (std::size_t k = 0; k < r.vote.size(); ++k) {
    const JobSnapshot& m = r.vote[k].best;
    members.push_back(
        {{"seed", r.vote[k].seed},
         {"evolution", scores_json(m.training, r.fitness)},
         {"validation", r.dataset.validation.empty() ? nlohmann::json(nullptr) : scores_json(m.validation, r.fitness)},
         {"endpoint", endpoint_json(m.best.endpoint)},
         {"inverted", m.inverted},
         {"evaluations", m.evaluations},
         {"seconds", m.seconds},
         {"stop_reason", m.stop_reason},
         {"operations", programs[k].ops.size()}});
  }
  return {{"quorum", r.quorum}, {"members", members}};
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace

void write_report(const std::filesystem::path& dir, const TrainingReport& r, const WriteOptions& options) {
  const Dataset& dataset = r.dataset;
  const ReportSettings& settings = r.settings;
  std::filesystem::create_directories(dir);
  const JobSnapshot& b = r.best;
  if (!b.has_best) throw std::runtime_error("the run ended before any individual was evaluated");
  const bool voting = !r.vote.empty();
  // Only what the seed and settings determine goes into best.json, so one island and one seed give the
  // same file byte for byte; times go to summary.json.
  const std::vector<const JobSnapshot*> members = member_runs(r);
  const Vote trained =
      voting ? vote_of_bests(members, r.quorum, r.fitness) : Vote::of(Detector{b.best, r.fitness, b.inverted});
  const std::vector<Phenotype> programs = decode(trained);
  const JobSnapshot totals = voting ? vote_totals(members, r.members_at_once) : b;
  // The training scores that best.json and the summary state are on the training images as given: the search may
  // have evolved on fewer (some held out) or more (photometric copies), and `cgpip export` prunes against these.
  const Scores training = [&] {
    if (voting) return codegen::score_vote(trained, dataset.train, {}).training;
    Evaluator on_training(dataset.train, r.fitness, EvaluatorOptions{.cache = false});
    return scores_of(on_training.evaluate(programs.front()), b.inverted);
  }();
  nlohmann::json meta = {{"training_fitness", training.fitness}, {"dataset", dataset.name}, {"seed", settings.seed}};
  // What the search optimised, so that `cgpip export` prunes by it (export_detector.hpp).
  if (r.fitness == FitnessType::mcc) meta["fitness_aggregate"] = std::string(to_string(settings.search.aggregate));
  meta.update(codegen::training_images_meta(dataset));
  save_vote(dir / "best.json", trained, meta);

  std::ostringstream csv;
  // A vote's members each have their own history, in turn; the last column says whose a row is.
  csv << "seconds,evaluations,island,claimed_fitness,best_fitness,validation_" << to_string(r.fitness) << ",improved"
      << (voting ? ",member\n" : "\n");
  csv << std::setprecision(10);
  const auto rows = [&](const std::vector<SyncRecord>& history, int member) {
    for (const SyncRecord& h : history) {
      csv << h.seconds << ',' << h.evaluations << ',' << h.island << ',' << h.claimed_fitness << ',' << h.best_fitness
          << ',' << h.validation << ',' << (h.improved ? 1 : 0);
      if (member > 0) csv << ',' << member;
      csv << '\n';
    }
  };
  if (voting)
    for (std::size_t k = 0; k < r.vote.size(); ++k) rows(r.vote[k].history, static_cast<int>(k) + 1);
  else
    rows(r.history, 0);
  write_text(dir / "history.csv", csv.str());

  const auto& shown = dataset.validation.empty() ? dataset.train : dataset.validation;
  std::vector<std::pair<std::string, cv::Mat>> sheet;
  // Each validation image's score: which new images fail, and how far the validation MCC could move with others.
  nlohmann::json per_image = nlohmann::json::array();
  std::vector<Confusion> confusions;
  const bool score_images = r.fitness == FitnessType::mcc && !dataset.validation.empty();
  for (const Sample& s : shown) {
    if (r.fitness == FitnessType::mcc) {
      const cv::Mat mask = vote_result(trained, programs, s.planes);
      if (score_images && !s.target.empty()) {
        confusions.push_back(confusion_of_masks(mask, s.target));
        per_image.push_back({{"name", s.name}, {"mcc", confusions.back().mcc()}});
      }
      write_detection(dir, s.name, s.frame, mask, s.target);
      sheet.emplace_back(s.name, s.target.empty() ? codegen::detection_overlay(s.frame, mask)
                                                  : codegen::truth_overlay(s.frame, mask, s.target));
    } else {
      const cv::Mat out = run_program(programs.front(), s.planes);
      write_filtered(dir, s.name, out);
      sheet.emplace_back(s.name, ops::saturate8(out));
    }
  }
  // All detections in one picture, to be looked at first.
  if (!sheet.empty() && !cv::imwrite((dir / "overview.png").string(), contact_sheet(sheet)))
    throw std::runtime_error("cannot write " + (dir / "overview.png").string());

  // The front of a run with the time objective: the islands' archives of offspring when they ran in this
  // process, a cluster job's accepted bests otherwise.
  std::vector<codegen::FrontEntry> front;
  std::optional<std::size_t> best_in_front;
  // A failure here must not lose the run's results either: it is reported, and the rest is written.
  if (settings.search.time_objective && !voting && (r.islands || r.job_front)) {
    try {
      ParetoFront merged;
      if (r.islands)
        for (const IslandReport& run : r.islands->runs) merged.merge(run.front);
      else
        merged = *r.job_front;
      front = codegen::front_entries(merged, dataset, r.fitness);
      for (std::size_t i = 0; i < front.size(); ++i)
        if (front[i].detector.genome == b.best) best_in_front = i;
      codegen::save_front(dir / "front.json", front);
      write_text(dir / "front.svg", codegen::front_svg(front, best_in_front));
    } catch (const std::exception& e) {
      std::cerr << "cgpip: warning: the quality-against-time front was not written: " << e.what() << "\n";
      front.clear();
      best_in_front.reset();
    }
  }

  // Every trained detector leaves with its code, graph and report. A failure here must not lose the run's
  // results, which are written already, so it is reported and the run goes on.
  nlohmann::json exported = nullptr;
  if (options.export_code && voting) {
    try {
      codegen::VoteExportRequest request;
      request.vote = trained;
      request.meta = meta;
      request.source = (dir / "best.json").string();
      request.dataset = &dataset;
      const codegen::VoteExportSummary e = codegen::export_vote(request, dir / "export");
      if (options.progress) std::cerr << "cgpip: " << codegen::describe(e, dir / "export");
      exported = {{"folder", (dir / "export").string()},
                  {"class", e.class_name},
                  {"operations", e.operations},
                  {"operations_before", e.operations_before},
                  {"vote", {{"members", e.vote.members.size()}, {"quorum", e.vote.quorum}}},
                  {"notes", e.notes}};
    } catch (const std::exception& e) {
      std::cerr << "cgpip: warning: the export of the vote failed: " << e.what() << "\n";
      exported = {{"error", e.what()}};
    }
  } else if (options.export_code) {
    try {
      codegen::ExportRequest request;
      request.detector = trained.members.front();
      request.meta = meta;
      request.source = (dir / "best.json").string();
      request.dataset = &dataset;
      if (!front.empty()) {
        request.front_svg = codegen::front_svg(front, best_in_front);
        request.front_note =
            std::to_string(front.size()) + (r.islands ? " programs of the run" : " of the job's accepted bests") +
            " that no other beats in both " + "training quality and time per frame (front.json); " +
            (best_in_front ? "the ringed one is this detector, the run's best. "
                           : "this detector, chosen on held-out training images, is not among them. ") +
            "`cgpip export best.json --max-ms N` exports the best of those measured within N ms.";
      }
      const codegen::ExportSummary e = codegen::export_detector(request, dir / "export");
      if (options.progress) std::cerr << "cgpip: " << codegen::describe(e, dir / "export");
      exported = {{"folder", (dir / "export").string()}, {"class", e.class_name},
                  {"active_nodes", e.active_nodes},      {"operations", e.operations},
                  {"inverted", e.detector.inverted},     {"notes", e.notes}};
      if (e.pruning)
        exported["pruning"] = {{"fitness", codegen::pruning_fitness_name(e)},
                               {"active_nodes_before", e.pruning->active_before},
                               {"operations_before", e.pruning->operations_before},
                               {"fitness_before", e.pruning->fitness_before},
                               {"fitness_after", e.pruning->fitness_after}};
    } catch (const std::exception& e) {
      std::cerr << "cgpip: warning: the export of the detector failed: " << e.what() << "\n";
      exported = {{"error", e.what()}};
    }
  }

  // A vote's validation score is its masks'; one detector's is the one its run was scored by, which they add up to.
  Scores validation = b.validation;
  if (voting && score_images) {
    Confusion sum;
    for (const Confusion& c : confusions) sum += c;
    validation = scores_of_counts(sum);
  }
  std::optional<ScoreInterval> interval;
  if (score_images && confusions.size() == dataset.validation.size()) {
    interval = mcc_interval(confusions);
    if (options.progress) {
      const auto worst = std::min_element(confusions.begin(), confusions.end(),
                                          [](const Confusion& x, const Confusion& y) { return x.mcc() < y.mcc(); });
      std::ostringstream line;
      line << std::fixed << std::setprecision(3) << "cgpip: validation MCC " << validation.mcc()
           << (voting ? " (the vote of " + std::to_string(r.vote.size()) + ")" : std::string()) << " on "
           << interval->images << " images; with other images like them, drawn again from these, 95% of it lies in "
           << interval->low << ".." << interval->high << "; the worst image is "
           << per_image[static_cast<std::size_t>(worst - confusions.begin())]["name"].get<std::string>() << " (MCC "
           << worst->mcc() << ")\n";
      std::cerr << line.str();
    }
  }

  std::size_t active_nodes = 0, operations = 0;
  for (const Phenotype& p : programs) active_nodes += p.active_nodes.size(), operations += p.ops.size();
  // A cluster job's islands keep their counters to themselves, so its summary shows zeros here.
  const IslandPoolReport isl = r.islands.value_or(IslandPoolReport{});
  nlohmann::json summary = {
      {"dataset",
       {{"name", dataset.name},
        {"root", dataset.root.string()},
        {"training_images", dataset.train.size()},
        {"validation_images", dataset.validation.size()},
        {"planes", dataset.plane_count()}}},
      {"fitness_type", std::string(to_string(r.fitness))},
      {"training", scores_json(training, r.fitness)},
      // A vote's members each evolved on their own: their scores are under "vote".
      {"evolution", voting ? nlohmann::json(nullptr) : scores_json(b.training, r.fitness)},
      {"validation", dataset.validation.empty() ? nlohmann::json(nullptr) : scores_json(validation, r.fitness)},
      {"validation_images", interval ? nlohmann::json{{"mcc_low", interval->low},
                                                      {"mcc_high", interval->high},
                                                      {"resamples", interval->resamples},
                                                      {"per_image", per_image}}
                                     : nlohmann::json(nullptr)},
      {"selection",
       settings.search.selection_share > 0 && !voting ? scores_json(b.selection, r.fitness) : nlohmann::json(nullptr)},
      {"endpoint", voting ? nlohmann::json(nullptr) : endpoint_json(b.best.endpoint)},
      {"inverted", voting ? nlohmann::json(nullptr) : nlohmann::json(b.inverted)},
      {"vote", voting ? vote_json(r, programs) : nlohmann::json(nullptr)},
      {"evaluations", totals.evaluations},
      {"evaluations_at_best", totals.evaluations_at_best},
      {"seconds", totals.seconds},
      {"seconds_at_best", totals.seconds_at_best},
      {"evaluations_per_second", totals.seconds > 0 ? static_cast<double>(totals.evaluations) / totals.seconds : 0.0},
      {"stop_reason", totals.stop_reason},
      {"syncs", totals.syncs},
      {"rejected_claims", totals.rejected_claims},
      {"active_nodes", active_nodes},
      {"operations", operations},
      {"settings",
       {{"islands", settings.islands},
        {"graph_length", settings.graph_length},
        {"seed", settings.seed},
        {"max_evaluations", settings.stop.max_evaluations},
        {"target_fitness", settings.stop.target_fitness},
        {"time_limit_seconds", settings.stop.time_limit_seconds},
        {"cache_mb", settings.cache_mb},
        {"vote", voting ? r.vote.size() : std::size_t{1}},
        {"search",
         {{"endpoints", settings.search.endpoints.to_string()},
          {"parsimony", settings.search.parsimony},
          {"parsimony_price", settings.search.parsimony_price},
          {"augment", settings.search.augment},
          {"mirror", settings.search.mirror},
          {"selection_share", settings.search.selection_share},
          {"fitness_aggregate", std::string(to_string(settings.search.aggregate))},
          {"objectives", settings.search.time_objective ? "quality,time" : "quality"},
          {"restart_after", settings.search.restart_after},
          {"described", describe(settings.search)}}}}},
      {"front", settings.search.time_objective ? nlohmann::json{{"file", "front.json"},
                                                                {"points", front.size()},
                                                                {"best_on_front", best_in_front.has_value()}}
                                               : nlohmann::json()},
      {"evaluator",
       {{"programs_run", isl.stats.evaluations},
        {"operations_computed", isl.stats.operations_computed},
        {"operations_reused", isl.stats.operations_reused},
        {"programs_rejected_early", isl.stats.rejected},
        {"images_skipped", isl.stats.images_skipped},
        {"programs_recalled", isl.stats.recalled},
        {"peak_cache_bytes", isl.peak_cache_bytes}}},
      {"warnings", dataset.warnings},
      {"export", exported}};
  write_text(dir / "summary.json", summary.dump(2) + "\n");
}

}  // namespace cgpip
