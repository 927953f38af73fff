#include "cgpip/robot_bridge/recorder.hpp"

#include <cstdio>
#include <stdexcept>

namespace cgpip::robot_bridge {

Recorder::Recorder(std::filesystem::path dir, double min_interval)
    : dir_(std::move(dir)), min_interval_(min_interval) {}

bool Recorder::record(const std::string& folder, const std::string& eye, const cv::Mat& frame, const cv::Mat& mask,
                      double now) {
  const std::string key = folder + "/" + eye;
  if (auto it = last_.find(key); it != last_.end() && now - it->second < min_interval_) return false;
  last_[key] = now;
  const std::filesystem::path root = folder.empty() ? dir_ : dir_ / folder;
  auto writer = writers_.find(root.string());
  if (writer == writers_.end()) {
    // No validation folder and no owned prefix: a session adds to what earlier sessions recorded.
    writer = writers_
                 .emplace(root.string(),
                          DatasetWriter(root, {.kind = TargetKind::mask, .validation = false, .owned_prefix = ""}))
                 .first;
  }
  // Names sort in time order and never collide across runs of one session (the counter restarts, the time
  // does not).
  char stem[96];
  std::snprintf(stem, sizeof stem, "rec_%012.3f_%s", now, eye.c_str());
  writer->second.write(DatasetPart::train, stem, frame, mask);
  ++saved_;
  return true;
}

}  // namespace cgpip::robot_bridge
