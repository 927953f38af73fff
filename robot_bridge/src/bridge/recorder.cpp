#include "cgpip/robot_bridge/bridge/recorder.hpp"

#include <cstdio>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace cgpip::bridge {

Recorder::Recorder(std::filesystem::path dir, double min_interval) : dir_(std::move(dir)), min_interval_(min_interval) {}

bool Recorder::record(const std::string& folder, const std::string& eye, const cv::Mat& frame, const cv::Mat& mask,
                      double now) {
  const std::string key = folder + "/" + eye;
  if (auto it = last_.find(key); it != last_.end() && now - it->second < min_interval_) return false;
  last_[key] = now;
  const std::filesystem::path root = folder.empty() ? dir_ : dir_ / folder;
  std::filesystem::create_directories(root / "images");
  std::filesystem::create_directories(root / "masks");
  // Names sort in time order and never collide across runs of one session (the counter restarts, the time
  // does not).
  char name[96];
  std::snprintf(name, sizeof name, "rec_%012.3f_%s.png", now, eye.c_str());
  if (!cv::imwrite((root / "images" / name).string(), frame) || !cv::imwrite((root / "masks" / name).string(), mask))
    throw std::runtime_error("cannot write " + (root / name).string());
  ++saved_;
  return true;
}

}  // namespace cgpip::bridge
