#pragma once
// `cgpip export` as a library call: prune a genome against its training images, write its C++ (plain
// OpenCV or icVision), pruned.json, graph.svg and report.html into one folder.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cgpip/codegen/detector_scores.hpp"
#include "cgpip/codegen/emit_cpp.hpp"
#include "cgpip/codegen/prune.hpp"
#include "cgpip/datasets/dataset.hpp"
#include "cgpip/genome/genome.hpp"

namespace cgpip {

struct ExportRequest {
  Genome genome;
  nlohmann::json meta = nlohmann::json::object();  // best.json's meta: fitness_type, inverted, training_fitness, ...
  std::string source = "best.json";                // named in the generated comments and the report
  std::string name;                                // class <name>Filter; empty: from the dataset's name
  ExportTarget target = ExportTarget::plain;
  bool prune = true;
  bool graph = true;
  bool report = true;
  double timing_seconds = 0.4;                     // per frame size in the report; 0: no timing
  // Training and validation images: pruning, scores, thumbnails, overlays. Null: none of these, and the
  // polarity comes from meta's "inverted".
  const Dataset* dataset = nullptr;
};

struct ExportSummary {
  std::string class_name;
  FitnessType type = FitnessType::mcc;
  bool inverted = false;
  std::optional<PruneResult> pruning;
  std::optional<DetectorScores> before, after;
  int active_nodes = 0, operations = 0;  // of the exported program
  std::vector<std::filesystem::path> files;
  std::vector<std::string> notes;        // what was skipped and why, mismatches with meta
};

ExportSummary export_detector(const ExportRequest& request, const std::filesystem::path& out_dir);

// A few lines for the terminal: what was written, nodes before and after pruning, scores.
std::string describe(const ExportSummary& summary, const std::filesystem::path& out_dir);

}  // namespace cgpip
