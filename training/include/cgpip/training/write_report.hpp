#pragma once
// A run's outputs in a folder: the detector, its scores and history, its masks and overlays, its export.

#include <filesystem>

#include "cgpip/training/training_report.hpp"

namespace cgpip {

struct WriteOptions {
  bool export_code = true;  // also DIR/export/ (codegen/export_detector.hpp)
  bool progress = true;     // say what the export wrote
};

// best.json, history.csv, summary.json and the validation (or, without one, training) masks/ and
// overlays/ (Type B) or outputs/ (Type A) with overview.png; with options.export_code also export/, the
// pruned detector as C++ with its graph and report. best.json records the report's training and validation
// images (codegen/training_images.hpp), so that `cgpip export` can prune against them later.
void write_report(const std::filesystem::path& dir, const TrainingReport& report, const WriteOptions& options);

}  // namespace cgpip
