#pragma once
// `cgpip export` as a library call: prune a detector against its training images, write its C++ (plain
// OpenCV or icVision), pruned.json, graph.svg, report.html and the manifest export.json (export_manifest.hpp,
// the one place that says which file is which) into one folder.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cgpip/codegen/detector_scores.hpp"
#include "cgpip/codegen/emit_cpp.hpp"
#include "cgpip/codegen/export_manifest.hpp"
#include "cgpip/codegen/prune.hpp"
#include "cgpip/datasets/dataset.hpp"
#include "cgpip/genome/detector.hpp"
#include "cgpip/genome/vote.hpp"

namespace cgpip::codegen {

// What an export is asked for, whatever it exports.
struct ExportOptions {
  nlohmann::json meta = nlohmann::json::object();  // best.json's free-form meta: training_fitness, dataset, images, ...
  std::string source = "best.json";                // named in the generated comments and the report
  std::string name;                                // class <name>Filter; empty: from the dataset's name
  ExportTarget target = ExportTarget::plain;
  // The class also labels the objects of its mask (emit_cpp.hpp), with cgpip_instances.hpp beside it; detectors
  // only. None: a mask only, as before.
  std::optional<cgpip::instances::InstanceMethod> instances;
  bool prune = true;
  bool graph = true;
  bool report = true;
  double timing_seconds = 0.4;  // per frame size in the report; 0: no timing
  // Training and validation images: pruning, scores, thumbnails, overlays. Null: none of these, and the
  // polarity is the detector's.
  const Dataset* dataset = nullptr;
  // The run's quality-against-time front for report.html (detector_front.hpp), and what it says of this detector.
  std::string front_svg, front_note;
};

struct ExportRequest : ExportOptions {
  Detector detector;
};

struct ExportSummary {
  std::string class_name;
  Detector detector;  // as exported (pruned.json): pruned, with the polarity its training images give it
  ExportManifest manifest;
  std::optional<PruneResult> pruning;
  // The fitness that pruning kept (and PruneResult's fitnesses are in): the one the detector was trained with,
  // from best.json's meta.fitness_aggregate (pooled when absent: files from before it was recorded).
  MccAggregate trained_aggregate = MccAggregate::pooled;
  std::optional<DetectorScores> before, after;
  int active_nodes = 0, operations = 0;  // of the exported program
  std::vector<std::filesystem::path> files;
  std::vector<std::string> notes;  // what was skipped and why, mismatches with meta
};

ExportSummary export_detector(const ExportRequest& request, const std::filesystem::path& out_dir);

// What PruneResult's fitnesses measure: "mean absolute error", or the Type B aggregate ("per-image MCC", ...).
std::string pruning_fitness_name(const ExportSummary& summary);

// A few lines for the terminal: what was written, nodes before and after pruning, scores, and how instances are
// labelled when they are.
std::string describe(const ExportSummary& summary, const std::filesystem::path& out_dir);

// A vote of detectors (genome/vote.hpp, `cgpip train --vote`), exported as one class (emit_vote) with the same
// files: each member is pruned against the training images by the fitness its search optimised, and keeps the
// polarity its pruned program has on them; the vote is scored from its masks. pruned.json is the pruned vote
// (version 3), and report.html shows each member's graph and its scores alone. No front: a vote has none. A vote of
// one member is exported by export_detector.
struct VoteExportRequest : ExportOptions {
  Vote vote;
};

struct VoteExportSummary {
  std::string class_name;
  Vote vote;  // as exported (pruned.json)
  ExportManifest manifest;
  std::vector<PruneResult> pruning;                          // each member's, when pruned
  std::optional<DetectorScores> before, after;               // of the vote, before and after pruning
  std::vector<std::optional<DetectorScores>> member_scores;  // each pruned member alone
  int operations_before = 0, operations = 0;                 // of all the members together
  std::vector<std::filesystem::path> files;
  std::vector<std::string> notes;
};

VoteExportSummary export_vote(const VoteExportRequest& request, const std::filesystem::path& out_dir);
std::string describe(const VoteExportSummary& summary, const std::filesystem::path& out_dir);

}  // namespace cgpip::codegen
